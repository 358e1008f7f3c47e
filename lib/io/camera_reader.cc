// camera.yaml in either of its two forms (docs/session-format.md):
//  * OpenCV FileStorage YAML, recognised by its first line "%YAML:1.0" (or
//    "%YAML 1.0"), read with yaml-cpp as cv::FileStorage would read it;
//  * ROS camera_info YAML (camera_calibration), read with yaml-cpp.
// Distortion: N in {0, 4, 5, 8, 12, 14} for OpenCV; for ROS plumb_bob needs
// 5 and rational_polynomial 8 coefficients. Zero coefficients (an already
// rectified camera) are accepted in both forms. Keys other than the ones
// read (camera_name, rectification_matrix, projection_matrix, ...) are
// ignored: calibration tools add their own.

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <new>
#include <sstream>
#include <stdexcept>

#include "pushlab/io/camera_model.h"
#include "pushlab/io/csv_reader.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/yaml_error.h"
#include "pushlab/io/yaml_reader.h"

namespace pushlab {
namespace {

bool valid_distortion_count(size_t n) {
  return n == 0 || n == 4 || n == 5 || n == 8 || n == 12 || n == 14;
}

// Checks shared by both forms.
}  // namespace

void validate_camera_model(const std::string& file, const CameraModel& c) {
  if (c.width <= 0) {
    throw_at_key(file, "image_width",
                 fmt::format("expected a positive integer, got {}", c.width));
  }
  if (c.height <= 0) {
    throw_at_key(file, "image_height",
                 fmt::format("expected a positive integer, got {}", c.height));
  }
  const cv::Matx33d& k = c.camera_matrix;
  for (int i = 0; i < 9; ++i) {
    if (!std::isfinite(k.val[i])) {
      throw_at_key(file, "camera_matrix", "expected finite numbers");
    }
  }
  if (!(k(0, 0) > 0) || !(k(1, 1) > 0)) {
    throw_at_key(file, "camera_matrix",
                 fmt::format("expected positive fx and fy, got fx={} fy={}",
                             k(0, 0), k(1, 1)));
  }
  if (k(1, 0) != 0 || k(2, 0) != 0 || k(2, 1) != 0 || k(2, 2) != 1) {
    throw_at_key(
        file, "camera_matrix",
        fmt::format("expected an upper-triangular intrinsic matrix with last "
                    "row [0 0 1], got rows [{} {} {}] [{} {} {}] [{} {} {}]",
                    k(0, 0), k(0, 1), k(0, 2), k(1, 0), k(1, 1), k(1, 2),
                    k(2, 0), k(2, 1), k(2, 2)));
  }
  if (!valid_distortion_count(c.distortion.size())) {
    throw_at_key(file, "distortion_coefficients",
                 fmt::format("expected 0, 4, 5, 8, 12 or 14 coefficients, "
                             "got {}",
                             c.distortion.size()));
  }
  for (double d : c.distortion) {
    if (!std::isfinite(d)) {
      throw_at_key(file, "distortion_coefficients", "expected finite numbers");
    }
  }
  // A sensor reads its whole frame well within a second; negative: its
  // rows are read from the bottom up (a camera mounted upside down).
  if (!(std::abs(c.line_delay_s) * c.height < 1)) {
    throw_at_key(file, "line_delay_s",
                 fmt::format("expected the time between two rows' readings "
                             "in seconds (negative: read bottom to top), "
                             "under 1 s over the {} rows, got {}",
                             c.height, c.line_delay_s));
  }
}

namespace {

// image_width and image_height, keyed alike in both forms.
CameraModel image_size(const YamlReader& r, const YAML::Node& root) {
  CameraModel c;
  c.width =
      r.integer(r.required(root, "image_width", "image_width"), "image_width");
  c.height = r.integer(r.required(root, "image_height", "image_height"),
                       "image_height");
  return c;
}

// The OpenCV form, read with yaml-cpp rather than cv::FileStorage: OpenCV
// 4.6's YAML parser loops for ever on some damaged files (fuzzing found a
// 20-byte one), and pushlab must not hang whatever it is fed. The form is
// YAML but for its first line, "%YAML:1.0", which yaml-cpp does not take
// as a directive; it is blanked, keeping the line numbers.
class OpenCvCameraParser : public YamlReader {
 public:
  OpenCvCameraParser(std::string file, YAML::Node root)
      : YamlReader(std::move(file)), root_(root) {}

  // An !!opencv-matrix {rows, cols, dt, data} of at most max_elements
  // one-channel numbers, row-major, as cv::FileStorage would read them.
  std::vector<double> matrix(const std::string& key, int max_elements,
                             int* rows, int* cols) const {
    const YAML::Node node = required(root_, key, key);
    const std::string& tag = node.Tag();
    if (!node.IsMap() || tag.size() < 13 ||
        tag.compare(tag.size() - 13, 13, "opencv-matrix") != 0) {
      fail(key, node, "expected an !!opencv-matrix (rows, cols, dt, data)");
    }
    *rows = integer(required(node, "rows", key + ".rows"), key + ".rows");
    *cols = integer(required(node, "cols", key + ".cols"), key + ".cols");
    if (*rows < 0 || *cols < 0 ||
        static_cast<long>(*rows) * *cols > max_elements) {
      fail(key, node,
           fmt::format("expected at most {} elements, got rows {} and cols {}",
                       max_elements, *rows, *cols));
    }
    const YAML::Node dt_node = required(node, "dt", key + ".dt");
    std::string dt = dt_node.IsScalar() ? dt_node.Scalar() : "";
    if (dt.size() == 2 && dt[0] == '1') dt.erase(0, 1);
    if (dt.size() != 1 ||
        std::string("ucwsifd").find(dt[0]) == std::string::npos) {
      fail(key + ".dt", dt_node,
           "expected the type of one-channel numbers: u, c, w, s, i, f or d");
    }
    const YAML::Node data = required(node, "data", key + ".data");
    if (!data.IsSequence()) fail(key + ".data", data, "expected a list");
    if (data.size() != static_cast<size_t>(*rows) * *cols) {
      fail(key, node,
           fmt::format("expected rows x cols = {} numbers in data, got {}",
                       *rows * *cols, data.size()));
    }
    std::vector<double> values;
    for (size_t i = 0; i < data.size(); ++i) {
      const std::string at = fmt::format("{}.data[{}]", key, i);
      double v = number(data[i], at);
      if (dt[0] == 'f') {
        v = static_cast<float>(v);  // stored as float, as OpenCV would
      } else if (dt[0] != 'd' && v != std::floor(v)) {
        fail(at, data[i],
             fmt::format("expected a whole number (dt {}), got {}", dt, v));
      }
      values.push_back(v);
    }
    return values;
  }

  CameraModel parse() const {
    if (!root_.IsMap()) {
      throw_in_file(file(),
                    "not a valid OpenCV FileStorage YAML: expected a mapping "
                    "of image_width, image_height, camera_matrix and "
                    "distortion_coefficients");
    }
    CameraModel c = image_size(*this, root_);
    int rows = 0, cols = 0;
    const std::vector<double> k = matrix("camera_matrix", 9, &rows, &cols);
    if (rows != 3 || cols != 3) {
      fail(
          "camera_matrix", root_["camera_matrix"],
          fmt::format("expected a 3x3 !!opencv-matrix, got {}x{}", rows, cols));
    }
    for (int i = 0; i < 9; ++i) c.camera_matrix.val[i] = k[i];
    c.distortion = matrix("distortion_coefficients", 14, &rows, &cols);
    if (!c.distortion.empty() && rows != 1 && cols != 1) {
      fail(
          "distortion_coefficients", root_["distortion_coefficients"],
          fmt::format("expected a 1xN !!opencv-matrix, got {}x{}", rows, cols));
    }
    if (const YAML::Node delay = root_["line_delay_s"]) {
      c.line_delay_s = number(delay, "line_delay_s");
    }
    return c;
  }

 private:
  YAML::Node root_;
};

// The ROS form, keys as camera_calibration writes them.
class RosCameraParser : public YamlReader {
 public:
  RosCameraParser(std::string file, YAML::Node root)
      : YamlReader(std::move(file)), root_(root) {}

  // {rows, cols, data} with data.size() == rows * cols.
  std::vector<double> matrix(const std::string& key, int* rows,
                             int* cols) const {
    const YAML::Node node = required(root_, key, key);
    if (!node.IsMap()) {
      fail(key, node, "expected a mapping {rows, cols, data}");
    }
    *rows = integer(required(node, "rows", key + ".rows"), key + ".rows");
    *cols = integer(required(node, "cols", key + ".cols"), key + ".cols");
    const YAML::Node data = required(node, "data", key + ".data");
    if (!data.IsSequence()) fail(key + ".data", data, "expected a list");
    std::vector<double> values;
    for (size_t i = 0; i < data.size(); ++i) {
      values.push_back(number(data[i], fmt::format("{}.data[{}]", key, i)));
    }
    if (*rows < 0 || *cols < 0 ||
        values.size() != static_cast<size_t>(*rows) * (*cols)) {
      fail(key + ".data", data,
           fmt::format("expected rows x cols = {}x{} values, got {}", *rows,
                       *cols, values.size()));
    }
    return values;
  }

  CameraModel parse() const {
    if (!root_.IsMap()) {
      throw_in_file(file(), "expected a YAML mapping (ROS camera_info form)");
    }
    CameraModel c = image_size(*this, root_);
    int rows = 0, cols = 0;
    const std::vector<double> k = matrix("camera_matrix", &rows, &cols);
    if (rows != 3 || cols != 3) {
      fail("camera_matrix", root_["camera_matrix"],
           fmt::format("expected a 3x3 matrix, got {}x{}", rows, cols));
    }
    for (int i = 0; i < 9; ++i) c.camera_matrix.val[i] = k[i];

    const YAML::Node model_node =
        required(root_, "distortion_model", "distortion_model");
    const std::string model = model_node.IsScalar() ? model_node.Scalar() : "";
    if (model != "plumb_bob" && model != "rational_polynomial") {
      fail("distortion_model", model_node,
           fmt::format("expected plumb_bob or rational_polynomial, got '{}'",
                       model));
    }
    c.distortion = matrix("distortion_coefficients", &rows, &cols);
    const size_t expected = model == "plumb_bob" ? 5 : 8;
    if (!c.distortion.empty() && c.distortion.size() != expected) {
      fail("distortion_coefficients", root_["distortion_coefficients"],
           fmt::format("expected {} coefficients for {}, got {}", expected,
                       model, c.distortion.size()));
    }
    if (const YAML::Node delay = root_["line_delay_s"]) {
      c.line_delay_s = number(delay, "line_delay_s");
    }
    return c;
  }

 private:
  YAML::Node root_;
};

// Parses the text with yaml-cpp and reads it with Parser, each failure an
// InputError naming the file; `what` heads the messages of the form's
// syntax errors, `cannot` of yaml-cpp's other exceptions.
template <typename Parser>
CameraModel read_form(const std::string& path, const std::string& text,
                      const std::string& what, const std::string& cannot) {
  CameraModel c;
  try {
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::ParserException& e) {
      throw_at_line(path, e.mark.line + 1, what + yaml_syntax_message(e));
    }
    c = Parser(path, root).parse();
  } catch (const YAML::Exception& e) {
    throw_in_file(path, cannot + e.msg);
  }
  validate_camera_model(path, c);
  return c;
}

}  // namespace

CameraModel read_camera_model(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_in_file(path, "cannot open camera calibration file");
  std::stringstream read;
  read << in.rdbuf();
  std::string text = read.str();
  const size_t first_end = std::min(text.find('\n'), text.size());
  if (text.empty()) {
    throw_in_file(path,
                  "empty file: expected camera intrinsics "
                  "(OpenCV FileStorage or ROS camera_info YAML)");
  }
  if (text.rfind("%YAML:1.", 0) == 0 || text.rfind("%YAML 1.0", 0) == 0) {
    // yaml-cpp takes no "%YAML:1.0": the line is blanked, keeping the
    // line numbers.
    text.erase(0, first_end);
    const std::string opencv = "not a valid OpenCV FileStorage YAML: ";
    return read_form<OpenCvCameraParser>(path, text, opencv, opencv);
  }
  return read_form<RosCameraParser>(path, text, "", "cannot read YAML: ");
}

}  // namespace pushlab
