// Writes camera.yaml in the OpenCV FileStorage or the ROS camera_info form.
// The ROS form only knows plumb_bob (5) and rational_polynomial (8): 0 or 4
// coefficients are padded with zeros to 5 (the same model), 12 or 14 are cut
// to 8 when the extra thin-prism/tilt terms are zero and rejected otherwise.

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <opencv2/core/persistence.hpp>
#include <stdexcept>

#include "pushlab/io/camera_model.h"
#include "pushlab/io/output_dir.h"

namespace pushlab {
namespace {

std::string number_text(double value) {
  if (value == 0.0) return "0";
  return fmt::format("{}", value);
}

std::string opencv_text(const CameraModel& camera) {
  cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY |
                                  cv::FileStorage::FORMAT_YAML);
  fs << "image_width" << camera.width;
  fs << "image_height" << camera.height;
  fs << "camera_matrix" << cv::Mat(camera.camera_matrix);
  cv::Mat d(1, static_cast<int>(camera.distortion.size()), CV_64F);
  for (size_t i = 0; i < camera.distortion.size(); ++i) {
    d.at<double>(0, static_cast<int>(i)) = camera.distortion[i];
  }
  fs << "distortion_coefficients" << d;
  if (camera.line_delay_s != 0) fs << "line_delay_s" << camera.line_delay_s;
  return fs.releaseAndGetString();
}

void emit_matrix(YAML::Emitter& out, const char* key, int rows, int cols,
                 const std::vector<double>& data) {
  out << YAML::Key << key << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "rows" << YAML::Value << rows;
  out << YAML::Key << "cols" << YAML::Value << cols;
  out << YAML::Key << "data" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (double v : data) out << number_text(v);
  out << YAML::EndSeq << YAML::EndMap;
}

std::string ros_text(const CameraModel& camera) {
  std::vector<double> d = camera.distortion;
  if (d.size() <= 5) {
    d.resize(5, 0.0);
  } else if (d.size() > 8) {
    for (size_t i = 8; i < d.size(); ++i) {
      if (d[i] != 0) {
        throw std::invalid_argument(fmt::format(
            "{} distortion coefficients with non-zero terms beyond the 8th "
            "cannot be written as ROS camera_info",
            d.size()));
      }
    }
    d.resize(8);
  }
  const cv::Matx33d& k = camera.camera_matrix;
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "image_width" << YAML::Value << camera.width;
  out << YAML::Key << "image_height" << YAML::Value << camera.height;
  out << YAML::Key << "camera_name" << YAML::Value << "camera";
  emit_matrix(out, "camera_matrix", 3, 3,
              std::vector<double>(k.val, k.val + 9));
  out << YAML::Key << "distortion_model" << YAML::Value
      << (d.size() == 5 ? "plumb_bob" : "rational_polynomial");
  emit_matrix(out, "distortion_coefficients", 1, static_cast<int>(d.size()), d);
  emit_matrix(out, "rectification_matrix", 3, 3, {1, 0, 0, 0, 1, 0, 0, 0, 1});
  emit_matrix(out, "projection_matrix", 3, 4,
              {k(0, 0), k(0, 1), k(0, 2), 0, k(1, 0), k(1, 1), k(1, 2), 0,
               k(2, 0), k(2, 1), k(2, 2), 0});
  if (camera.line_delay_s != 0) {
    out << YAML::Key << "line_delay_s" << YAML::Value
        << number_text(camera.line_delay_s);
  }
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace

void write_camera_model(const std::string& path, const CameraModel& camera,
                        CameraFileForm form) {
  write_file_atomic(path, form == CameraFileForm::kOpenCv ? opencv_text(camera)
                                                          : ros_text(camera));
}

}  // namespace pushlab
