// camera.yaml in either of its two forms (docs/session-format.md):
//  * OpenCV FileStorage YAML, recognised by its first line "%YAML:1.0" (or
//    "%YAML 1.0"), read with cv::FileStorage;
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
#include <opencv2/core/persistence.hpp>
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

// OpenCV allocates rows x cols before it reads the data: a damaged size
// must be an error, not a 17 GB allocation (fuzzing found it).
void check_matrix_size(const std::string& path, const char* key,
                       const cv::FileNode& node, int max_elements) {
  if (!node.isMap()) {
    throw_at_key(path, key,
                 "expected an !!opencv-matrix (rows, cols, dt, data)");
  }
  const cv::FileNode rows = node["rows"], cols = node["cols"];
  if (!rows.isInt() || !cols.isInt()) {
    throw_at_key(path, key, "expected whole numbers for rows and cols");
  }
  const long r = static_cast<int>(rows), c = static_cast<int>(cols);
  if (r < 0 || c < 0 || r * c > max_elements) {
    throw_at_key(path, key,
                 fmt::format("expected at most {} elements, got rows {} and "
                             "cols {}",
                             max_elements, r, c));
  }
  const cv::FileNode data = node["data"];
  const long n = data.isSeq() ? static_cast<long>(data.size()) : 0;
  if (n != r * c) {
    throw_at_key(path, key,
                 fmt::format("expected rows x cols = {} numbers in data, got "
                             "{}",
                             r * c, n));
  }
}

CameraModel read_opencv_form(const std::string& path) {
  CameraModel c;
  try {
    cv::FileStorage fs(path,
                       cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML);
    if (!fs.isOpened()) throw_in_file(path, "cannot open as OpenCV YAML");
    const auto get_int = [&](const char* key) {
      const cv::FileNode node = fs[key];
      if (node.empty() || node.isNone()) {
        throw_at_key(path, key, "required key is missing");
      }
      if (!node.isInt()) {
        throw_at_key(path, key, "expected a positive integer");
      }
      return static_cast<int>(node);
    };
    c.width = get_int("image_width");
    c.height = get_int("image_height");

    const cv::FileNode k_node = fs["camera_matrix"];
    if (k_node.empty() || k_node.isNone()) {
      throw_at_key(path, "camera_matrix", "required key is missing");
    }
    check_matrix_size(path, "camera_matrix", k_node, 9);
    cv::Mat k;
    k_node >> k;
    if (k.rows != 3 || k.cols != 3 || k.channels() != 1) {
      throw_at_key(path, "camera_matrix",
                   fmt::format("expected a 3x3 !!opencv-matrix, got {}x{}",
                               k.rows, k.cols));
    }
    k.convertTo(k, CV_64F);
    for (int r = 0; r < 3; ++r) {
      for (int col = 0; col < 3; ++col) {
        c.camera_matrix(r, col) = k.at<double>(r, col);
      }
    }

    const cv::FileNode d_node = fs["distortion_coefficients"];
    if (d_node.empty() || d_node.isNone()) {
      throw_at_key(path, "distortion_coefficients", "required key is missing");
    }
    check_matrix_size(path, "distortion_coefficients", d_node, 14);
    cv::Mat d;
    d_node >> d;
    if (!d.empty()) {
      if ((d.rows != 1 && d.cols != 1) || d.channels() != 1) {
        throw_at_key(path, "distortion_coefficients",
                     fmt::format("expected a 1xN !!opencv-matrix, got {}x{}",
                                 d.rows, d.cols));
      }
      d.convertTo(d, CV_64F);
      d = d.reshape(1, 1);
      c.distortion.assign(d.begin<double>(), d.end<double>());
    }
    const cv::FileNode delay = fs["line_delay_s"];
    if (!delay.empty() && !delay.isNone()) {
      if (!delay.isReal() && !delay.isInt()) {
        throw_at_key(path, "line_delay_s",
                     "expected a number of seconds between two rows' "
                     "readings");
      }
      c.line_delay_s = static_cast<double>(delay);
    }
  } catch (const cv::Exception& e) {
    throw_in_file(
        path, fmt::format("not a valid OpenCV FileStorage YAML: {}", e.err));
  } catch (const std::length_error&) {
    // OpenCV's parser sizes a string from damaged text (fuzzing found it).
    throw_in_file(path,
                  "not a valid OpenCV FileStorage YAML: its parser read a "
                  "length beyond the file");
  } catch (const std::bad_alloc&) {
    throw_in_file(path,
                  "not a valid OpenCV FileStorage YAML: its parser asked for "
                  "more memory than the file can need");
  }
  validate_camera_model(path, c);
  return c;
}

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
    CameraModel c;
    c.width =
        integer(required(root_, "image_width", "image_width"), "image_width");
    c.height = integer(required(root_, "image_height", "image_height"),
                       "image_height");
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

CameraModel read_ros_form(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::ParserException& e) {
    throw_at_line(path, e.mark.line + 1, yaml_syntax_message(e));
  } catch (const YAML::Exception& e) {
    throw_in_file(path, fmt::format("cannot read YAML: {}", e.msg));
  }
  CameraModel c;
  try {
    c = RosCameraParser(path, root).parse();
  } catch (const YAML::Exception& e) {
    throw_in_file(path, fmt::format("cannot read YAML: {}", e.msg));
  }
  validate_camera_model(path, c);
  return c;
}

}  // namespace

CameraModel read_camera_model(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_in_file(path, "cannot open camera calibration file");
  std::string first_line;
  std::getline(in, first_line);
  if (!in && first_line.empty()) {
    throw_in_file(path,
                  "empty file: expected camera intrinsics "
                  "(OpenCV FileStorage or ROS camera_info YAML)");
  }
  if (first_line.rfind("%YAML:1.", 0) == 0 ||
      first_line.rfind("%YAML 1.0", 0) == 0) {
    return read_opencv_form(path);
  }
  return read_ros_form(path);
}

}  // namespace pushlab
