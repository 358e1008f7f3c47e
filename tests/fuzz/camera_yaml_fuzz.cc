// camera.yaml in either form, OpenCV FileStorage or ROS camera_info
// (lib/io/camera_reader.cc tells them by the first line).
#include "fuzz_target.h"
#include "pushlab/io/camera_model.h"

PUSHLAB_FUZZ_TARGET(camera_yaml) {
  pushlab::read_camera_model(
      pushlab::fuzz::write_fuzz_file("camera.yaml", bytes));
}
