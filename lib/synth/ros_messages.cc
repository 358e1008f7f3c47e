#include "pushlab/synth/ros_messages.h"

#include <fmt/format.h>

#include <stdexcept>
#include <utility>

#include "pushlab/io/ros_msg_definition.h"
#include "pushlab/io/ros_serializer.h"

namespace pushlab {
namespace {

// The .msg texts (ROS 1 common_msgs 1.13, sr_robot_msgs), comments trimmed.
constexpr const char* kHeaderMsg =
    "# Standard metadata for higher-level stamped data types.\n"
    "uint32 seq\n"
    "time stamp\n"
    "string frame_id\n";

constexpr const char* kImageMsg =
    "# This message contains an uncompressed image\n"
    "# (0, 0) is at top-left corner of image\n"
    "Header header\n"
    "uint32 height\n"
    "uint32 width\n"
    "string encoding\n"
    "uint8 is_bigendian\n"
    "uint32 step\n"
    "uint8[] data\n";

constexpr const char* kCompressedImageMsg =
    "# This message contains a compressed image\n"
    "Header header\n"
    "string format        # jpeg or png\n"
    "uint8[] data\n";

constexpr const char* kCameraInfoMsg =
    "# Meta information for a camera (comments trimmed)\n"
    "Header header\n"
    "uint32 height\n"
    "uint32 width\n"
    "string distortion_model\n"
    "float64[] D\n"
    "float64[9]  K # 3x3 row-major matrix\n"
    "float64[9]  R # 3x3 row-major matrix\n"
    "float64[12] P # 3x4 row-major matrix\n"
    "uint32 binning_x\n"
    "uint32 binning_y\n"
    "RegionOfInterest roi\n";

constexpr const char* kRegionOfInterestMsg =
    "uint32 x_offset\n"
    "uint32 y_offset\n"
    "uint32 height\n"
    "uint32 width\n"
    "bool do_rectify\n";

constexpr const char* kBiotacAllMsg =
    "Header header\n"
    "Biotac[5] tactiles\n";

constexpr const char* kBiotacMsg =
    "int16 pac0\n"
    "int16 pac1\n"
    "int16 pdc\n"
    "int16 tac\n"
    "int16 tdc\n"
    "int16[] electrodes\n";

constexpr const char* kBiotacNoElectrodesMsg =
    "int16 pac0\n"
    "int16 pac1\n"
    "int16 pdc\n"
    "int16 tac\n"
    "int16 tdc\n";

constexpr const char* kPushCommandMsg =
    "# One push command of the push-and-support protocol: an action pair, the\n"
    "# forward push from header.stamp (pushes.csv's t_start), then the move\n"
    "# back. The field names are pushes.csv's columns.\n"
    "Header header\n"
    "uint32 push_id\n"
    "float64 theta_deg\n"
    "float64 alpha_deg\n"
    "float64 distance_mm\n"
    "int32 sequence\n"
    "int32 repeat\n"
    "string label\n";

constexpr const char* kSpringField = "float64 spring_disp_mm\n";

// genmsg's compute_full_text: the type's text, then per dependency (depth
// first, in field order) a line of 80 '=', `MSG: pkg/Type` and its text,
// without the last newline.
RosMessageType make_type(
    const std::string& datatype, const std::string& text,
    const std::vector<std::pair<std::string, std::string>>& dependencies) {
  std::string full = text + "\n";
  for (const auto& [name, dependency] : dependencies) {
    full += std::string(80, '=') + "\nMSG: " + name + "\n" + dependency + "\n";
  }
  full.pop_back();
  RosMessageType type{datatype, "", full};
  type.md5sum = RosMsgDefinition(datatype, full, datatype).md5sum();
  return type;
}

void header(RosSerializer& s, const RosHeader& h) {
  s.u32(h.seq).time_ns(h.stamp_ns).string(h.frame_id);
}

}  // namespace

BiotacReading generated_biotac(std::int16_t pdc, BiotacLayout layout) {
  BiotacReading r;
  r.pac0 = 2048;
  r.pac1 = 2047;
  r.pdc = pdc;
  r.tac = 2040;
  r.tdc = 2800;
  if (layout == BiotacLayout::kCurrent) {
    for (int e = 0; e < 19; ++e) {
      r.electrodes.push_back(static_cast<std::int16_t>(3000 + 10 * e));
    }
  }
  return r;
}

const RosMessageType& ros_image_type() {
  static const RosMessageType type = make_type(
      "sensor_msgs/Image", kImageMsg, {{"std_msgs/Header", kHeaderMsg}});
  return type;
}

const RosMessageType& ros_compressed_image_type() {
  static const RosMessageType type =
      make_type("sensor_msgs/CompressedImage", kCompressedImageMsg,
                {{"std_msgs/Header", kHeaderMsg}});
  return type;
}

const RosMessageType& ros_camera_info_type() {
  static const RosMessageType type =
      make_type("sensor_msgs/CameraInfo", kCameraInfoMsg,
                {{"std_msgs/Header", kHeaderMsg},
                 {"sensor_msgs/RegionOfInterest", kRegionOfInterestMsg}});
  return type;
}

const RosMessageType& ros_biotac_all_type(BiotacLayout layout) {
  static const RosMessageType current = make_type(
      "sr_robot_msgs/BiotacAll", kBiotacAllMsg,
      {{"std_msgs/Header", kHeaderMsg}, {"sr_robot_msgs/Biotac", kBiotacMsg}});
  static const RosMessageType no_electrodes =
      make_type("sr_robot_msgs/BiotacAll", kBiotacAllMsg,
                {{"std_msgs/Header", kHeaderMsg},
                 {"sr_robot_msgs/Biotac", kBiotacNoElectrodesMsg}});
  return layout == BiotacLayout::kCurrent ? current : no_electrodes;
}

const RosMessageType& ros_push_command_type(bool with_spring) {
  static const RosMessageType plain =
      make_type("pushlab_msgs/PushCommand", kPushCommandMsg,
                {{"std_msgs/Header", kHeaderMsg}});
  static const RosMessageType spring = make_type(
      "pushlab_msgs/PushCommand", std::string(kPushCommandMsg) + kSpringField,
      {{"std_msgs/Header", kHeaderMsg}});
  return with_spring ? spring : plain;
}

std::vector<std::uint8_t> encode_ros_image(const RosHeader& h,
                                           const cv::Mat& image) {
  if (image.depth() != CV_8U ||
      (image.channels() != 1 && image.channels() != 3)) {
    throw std::invalid_argument(
        "sensor_msgs/Image: expected an 8-bit grey or BGR image");
  }
  const cv::Mat pixels = image.isContinuous() ? image : image.clone();
  const auto step = static_cast<std::uint32_t>(image.cols * image.channels());
  RosSerializer s;
  header(s, h);
  s.u32(static_cast<std::uint32_t>(image.rows))
      .u32(static_cast<std::uint32_t>(image.cols))
      .string(image.channels() == 1 ? "mono8" : "bgr8")
      .u8(0)
      .u32(step)
      .u8_array(pixels.data, static_cast<size_t>(step) * image.rows);
  return s.take();
}

std::vector<std::uint8_t> encode_ros_compressed_image(
    const RosHeader& h, const std::string& format,
    const std::vector<std::uint8_t>& data) {
  RosSerializer s;
  header(s, h);
  s.string(format).u8_array(data.data(), data.size());
  return s.take();
}

std::vector<std::uint8_t> encode_ros_camera_info(const RosHeader& h,
                                                 const CameraModel& camera) {
  const size_t n = camera.distortion.size();
  if (n != 5 && n != 8) {
    throw std::invalid_argument(
        fmt::format("sensor_msgs/CameraInfo: expected 5 (plumb_bob) or 8 "
                    "(rational_polynomial) distortion coefficients, got {}",
                    n));
  }
  const cv::Matx33d& k = camera.camera_matrix;
  const double r[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const double p[12] = {k(0, 0), k(0, 1), k(0, 2), 0,       k(1, 0), k(1, 1),
                        k(1, 2), 0,       k(2, 0), k(2, 1), k(2, 2), 0};
  RosSerializer s;
  header(s, h);
  s.u32(static_cast<std::uint32_t>(camera.height))
      .u32(static_cast<std::uint32_t>(camera.width))
      .string(n == 5 ? "plumb_bob" : "rational_polynomial")
      .f64_array(camera.distortion)
      .f64_fixed(k.val, 9)
      .f64_fixed(r, 9)
      .f64_fixed(p, 12)
      .u32(0)
      .u32(0);
  // roi: all zeros, the full image.
  s.u32(0).u32(0).u32(0).u32(0).boolean(false);
  return s.take();
}

std::vector<std::uint8_t> encode_ros_biotac_all(
    const RosHeader& h, const std::array<BiotacReading, 5>& tactiles,
    BiotacLayout layout) {
  RosSerializer s;
  header(s, h);
  for (const BiotacReading& b : tactiles) {
    s.i16(b.pac0).i16(b.pac1).i16(b.pdc).i16(b.tac).i16(b.tdc);
    if (layout == BiotacLayout::kCurrent) s.i16_array(b.electrodes);
  }
  return s.take();
}

std::vector<std::uint8_t> encode_ros_push_command(const RosHeader& h,
                                                  const PushCommand& push) {
  // int32 has no "none": a log without repeat numbers has no message.
  if (!push.repeat) {
    throw std::invalid_argument(fmt::format(
        "pushlab_msgs/PushCommand: push {} has no repeat", push.push_id));
  }
  RosSerializer s;
  header(s, h);
  s.u32(static_cast<std::uint32_t>(push.push_id))
      .f64(push.theta_deg)
      .f64(push.alpha_deg)
      .f64(push.distance_mm)
      .i32(static_cast<std::int32_t>(push.sequence))
      .i32(static_cast<std::int32_t>(*push.repeat))
      .string(push.label);
  if (push.spring_disp_mm) s.f64(*push.spring_disp_mm);
  return s.take();
}

}  // namespace pushlab
