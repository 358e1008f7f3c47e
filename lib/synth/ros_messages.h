#pragma once

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "pushlab/io/bag_writer.h"
#include "pushlab/io/camera_model.h"
#include "pushlab/io/push_log.h"

namespace pushlab {

// The ROS 1 messages a generated session's bag holds, with their definitions
// as genmsg stores them in a bag (comments trimmed; the MD5 sums, which
// ignore comments, are genmsg's), and their encoders.

// std_msgs/Header.
struct RosHeader {
  std::uint32_t seq = 0;
  long long stamp_ns = 0;  // since the epoch
  std::string frame_id;
};

// Layouts of sr_robot_msgs/Biotac that recordings hold: the current one
// (pac0 pac1 pdc tac tdc, int16[] electrodes) and an older one without
// electrodes.
enum class BiotacLayout { kCurrent, kNoElectrodes };

// One BioTac of sr_robot_msgs/BiotacAll.
struct BiotacReading {
  std::int16_t pac0 = 0;
  std::int16_t pac1 = 0;
  std::int16_t pdc = 0;
  std::int16_t tac = 0;
  std::int16_t tdc = 0;
  std::vector<std::int16_t> electrodes;  // the current layout only
};

// A generated BioTac: `pdc` as simulated; pac, tac, tdc and the 19
// electrodes, which the generator does not simulate, hold constant values.
BiotacReading generated_biotac(std::int16_t pdc, BiotacLayout layout);

const RosMessageType& ros_image_type();
const RosMessageType& ros_compressed_image_type();
const RosMessageType& ros_camera_info_type();
const RosMessageType& ros_biotac_all_type(BiotacLayout layout);
// pushlab_msgs/PushCommand, with or without the spring_disp_mm field.
const RosMessageType& ros_push_command_type(bool with_spring);

// sensor_msgs/Image of an 8-bit image: mono8 (one channel) or bgr8 (three).
std::vector<std::uint8_t> encode_ros_image(const RosHeader& header,
                                           const cv::Mat& image);
// sensor_msgs/CompressedImage: `format` jpeg or png, and the file's bytes.
std::vector<std::uint8_t> encode_ros_compressed_image(
    const RosHeader& header, const std::string& format,
    const std::vector<std::uint8_t>& data);
// sensor_msgs/CameraInfo of a calibration: distortion plumb_bob (5
// coefficients) or rational_polynomial (8), R the identity, P = [K | 0].
std::vector<std::uint8_t> encode_ros_camera_info(const RosHeader& header,
                                                 const CameraModel& camera);
// sr_robot_msgs/BiotacAll, tactiles in the Shadow order ff mf rf lf th.
std::vector<std::uint8_t> encode_ros_biotac_all(
    const RosHeader& header, const std::array<BiotacReading, 5>& tactiles,
    BiotacLayout layout);
// pushlab_msgs/PushCommand of one push (header.stamp is its t_start), which
// must have a repeat number; with spring_disp_mm when the push has one, then
// of ros_push_command_type(true).
std::vector<std::uint8_t> encode_ros_push_command(const RosHeader& header,
                                                  const PushCommand& push);

}  // namespace pushlab
