#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace pushlab {

// Pinhole camera with OpenCV distortion coefficients (k1 k2 p1 p2 [k3 [k4 k5
// k6 [s1 s2 s3 s4 [tx ty]]]]). Pixel centres at integer coordinates (OpenCV).
struct CameraModel {
  int width = 0;
  int height = 0;
  cv::Matx33d camera_matrix = cv::Matx33d::eye();
  std::vector<double> distortion;  // N in {0, 4, 5, 8, 12, 14}
  // Rolling shutter: the time between the reading of two consecutive rows
  // (s); 0 for a global shutter or when not known.
  double line_delay_s = 0;

  double fx() const { return camera_matrix(0, 0); }
  double fy() const { return camera_matrix(1, 1); }
  double cx() const { return camera_matrix(0, 2); }
  double cy() const { return camera_matrix(1, 2); }
};

enum class CameraFileForm { kOpenCv, kRos };

// Reads camera.yaml in either form (OpenCV FileStorage or ROS camera_info);
// throws InputError naming the file and key.
CameraModel read_camera_model(const std::string& path);
// The checks every calibration passes, whatever it came from; throws
// InputError naming `file` and the key.
void validate_camera_model(const std::string& file, const CameraModel& c);
// Writes camera.yaml in the chosen form.
void write_camera_model(const std::string& path, const CameraModel& camera,
                        CameraFileForm form);

}  // namespace pushlab
