// camera.yaml in both forms (docs/session-format.md, "camera.yaml").

#include <gtest/gtest.h>

#include "io_test_session.h"
#include "pushlab/io/camera_model.h"
#include "pushlab/io/input_error.h"

namespace pushlab {
namespace {

using testing::test_dir;
using testing::write_text;

void expect_same(const CameraModel& a, const CameraModel& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  for (int i = 0; i < 9; ++i) {
    EXPECT_DOUBLE_EQ(a.camera_matrix.val[i], b.camera_matrix.val[i]) << i;
  }
  ASSERT_EQ(a.distortion.size(), b.distortion.size());
  for (size_t i = 0; i < a.distortion.size(); ++i) {
    EXPECT_DOUBLE_EQ(a.distortion[i], b.distortion[i]) << i;
  }
}

TEST(IoCamera, BothFormsReadTheSameModel) {
  const auto dir = test_dir("camera-forms");
  const CameraModel c = testing::test_camera();
  write_camera_model((dir / "cv.yaml").string(), c, CameraFileForm::kOpenCv);
  write_camera_model((dir / "ros.yaml").string(), c, CameraFileForm::kRos);
  EXPECT_EQ(testing::read_text(dir / "cv.yaml").rfind("%YAML:1.0", 0), 0u);
  EXPECT_NE(testing::read_text(dir / "ros.yaml")
                .find("distortion_model: "
                      "plumb_bob"),
            std::string::npos);
  const CameraModel a = read_camera_model((dir / "cv.yaml").string());
  const CameraModel b = read_camera_model((dir / "ros.yaml").string());
  expect_same(a, c);
  expect_same(b, c);
  EXPECT_EQ(a.fx(), 60.5);
  EXPECT_EQ(b.cy(), 23.75);
}

TEST(IoCamera, ReadsCameraCalibrationOutputAndRationalModel) {
  const auto dir = test_dir("camera-ros");
  write_text(dir / "c.yaml",
             "image_width: 640\nimage_height: 480\ncamera_name: usb_cam\n"
             "camera_matrix:\n  rows: 3\n  cols: 3\n"
             "  data: [500.1, 0, 319.5, 0, 501.2, 239.5, 0, 0, 1]\n"
             "distortion_model: rational_polynomial\n"
             "distortion_coefficients:\n  rows: 1\n  cols: 8\n"
             "  data: [0.1, -0.2, 0.001, 0.002, 0.05, 0.01, 0.02, 0.03]\n"
             "rectification_matrix:\n  rows: 3\n  cols: 3\n"
             "  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n");
  const CameraModel c = read_camera_model((dir / "c.yaml").string());
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.fy(), 501.2);
  ASSERT_EQ(c.distortion.size(), 8u);
  EXPECT_EQ(c.distortion[7], 0.03);
  // Written back in OpenCV form, it reads the same.
  write_camera_model((dir / "cv.yaml").string(), c, CameraFileForm::kOpenCv);
  expect_same(read_camera_model((dir / "cv.yaml").string()), c);
}

std::string camera_error(const std::string& name, const std::string& text) {
  const auto dir = test_dir(name);
  write_text(dir / "camera.yaml", text);
  try {
    read_camera_model((dir / "camera.yaml").string());
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

// A rolling shutter's line delay (optional) survives both forms; without
// it the camera is a global shutter (0).
TEST(IoCamera, LineDelayIsReadInBothForms) {
  const auto dir = test_dir("camera-line-delay");
  CameraModel c = testing::test_camera();
  EXPECT_EQ(read_camera_model((write_camera_model((dir / "gs.yaml").string(), c,
                                                  CameraFileForm::kRos),
                               dir / "gs.yaml")
                                  .string())
                .line_delay_s,
            0);
  // Negative: the rows are read from the bottom up.
  for (const double delay : {6.9e-5, -3e-5}) {
    c.line_delay_s = delay;
    write_camera_model((dir / "cv.yaml").string(), c, CameraFileForm::kOpenCv);
    write_camera_model((dir / "ros.yaml").string(), c, CameraFileForm::kRos);
    EXPECT_DOUBLE_EQ(read_camera_model((dir / "cv.yaml").string()).line_delay_s,
                     delay);
    EXPECT_DOUBLE_EQ(
        read_camera_model((dir / "ros.yaml").string()).line_delay_s, delay);
  }
}

TEST(IoCamera, RejectsBadCalibrationsNamingTheKey) {
  const std::string ros_k =
      "camera_matrix:\n  rows: 3\n  cols: 3\n"
      "  data: [500, 0, 320, 0, 500, 240, 0, 0, 1]\n";
  const std::string ros_d =
      "distortion_model: plumb_bob\ndistortion_coefficients:\n  rows: 1\n"
      "  cols: 5\n  data: [0, 0, 0, 0, 0]\n";
  struct Case {
    std::string text;
    std::string expect;
  } cases[] = {
      {"image_width: 0\nimage_height: 480\n" + ros_k + ros_d,
       "key 'image_width': expected a positive integer, got 0"},
      {"image_width: 640\nimage_height: 480\ncamera_matrix:\n  rows: 3\n"
       "  cols: 3\n  data: [500, 0, 320, 0, 500, 240, 0, 1, 1]\n" +
           ros_d,
       "key 'camera_matrix': expected an upper-triangular intrinsic matrix "
       "with last row [0 0 1]"},
      {"image_width: 640\nimage_height: 480\ncamera_matrix:\n  rows: 3\n"
       "  cols: 3\n  data: [500, 0, 320, 0, 500, 240, 0, 0]\n" +
           ros_d,
       "key 'camera_matrix.data': expected rows x cols = 3x3 values, got 8"},
      {"image_width: 640\nimage_height: 480\n" + ros_k + ros_d +
           "line_delay_s: -0.01\n",
       "key 'line_delay_s': expected the time between two rows' readings in "
       "seconds (negative: read bottom to top), under 1 s over the 480 rows, "
       "got -0.01"},
      {"image_width: 640\nimage_height: 480\n" + ros_k + ros_d +
           "line_delay_s: .nan\n",
       "key 'line_delay_s': expected a finite number (line 12)"},
      {"image_width: 640\nimage_height: 480\n" + ros_k +
           "distortion_model: equidistant\n",
       "key 'distortion_model': expected plumb_bob or rational_polynomial, "
       "got 'equidistant'"},
      {"image_width: 640\nimage_height: 480\n" + ros_k +
           "distortion_model: rational_polynomial\ndistortion_coefficients:\n"
           "  rows: 1\n  cols: 5\n  data: [0, 0, 0, 0, 0]\n",
       "key 'distortion_coefficients': expected 8 coefficients for "
       "rational_polynomial, got 5"},
      {"%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\ncamera_matrix: "
       "!!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
       "   data: [ -5., 0., 320., 0., 500., 240., 0., 0., 1. ]\n"
       "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n"
       "   dt: d\n   data: [ 0., 0., 0., 0., 0. ]\n",
       "key 'camera_matrix': expected positive fx and fy, got fx=-5"},
      {"%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\ncamera_matrix: "
       "!!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
       "   data: [ 5., 0., 320., 0., 500., 240., 0., 0., 1. ]\n"
       "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 3\n"
       "   dt: d\n   data: [ 0., 0., 0. ]\n",
       "key 'distortion_coefficients': expected 0, 4, 5, 8, 12 or 14 "
       "coefficients, got 3"},
      {"%YAML:1.0\n---\nimage_width: 640\n",
       "key 'image_height': required "
       "key is missing"},
      // A damaged file on which OpenCV 4.6's own parser looped for ever.
      {"%YAML:1.0\n---h:0\nima-\n",
       "not a valid OpenCV FileStorage YAML: expected a mapping"},
      {"%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\ncamera_matrix: "
       "!!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: 3d\n"
       "   data: [ 5., 0., 320., 0., 500., 240., 0., 0., 1. ]\n",
       "key 'camera_matrix.dt': expected the type of one-channel numbers"},
      {"%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\ncamera_matrix:\n"
       "   rows: 3\n   cols: 3\n   dt: d\n"
       "   data: [ 5., 0., 320., 0., 500., 240., 0., 0., 1. ]\n",
       "key 'camera_matrix': expected an !!opencv-matrix"},
      {"%YAML:1.0\n---\nimage_width: [640\n",
       "not a valid OpenCV "
       "FileStorage YAML"},
      {"", "empty file"},
  };
  int i = 0;
  for (const auto& c : cases) {
    const std::string msg =
        camera_error("camera-bad-" + std::to_string(i++), c.text);
    EXPECT_NE(msg.find(c.expect), std::string::npos)
        << "got: " << msg << "\nexpected: " << c.expect;
    EXPECT_NE(msg.find("camera.yaml"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace pushlab
