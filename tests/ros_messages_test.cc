// The messages of a generated session's bag: their stored definitions give
// genmsg's MD5 sums (the constants are genmsg's: the published sums of
// sensor_msgs and sr_robot_msgs, and for the other layouts genmsg 0.6's
// compute_md5 on their .msg text), and what is encoded decodes, by those
// definitions, to the values given.

#include "pushlab/synth/ros_messages.h"

#include <gtest/gtest.h>

#include <cstring>
#include <opencv2/imgproc.hpp>

#include "pushlab/io/bag_frames.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/ros_message.h"
#include "pushlab/io/ros_msg_definition.h"
#include "pushlab/io/ros_serializer.h"

namespace pushlab {
namespace {

struct KnownSum {
  const RosMessageType& type;
  const char* datatype;
  const char* md5sum;
};

TEST(RosMessages, DefinitionsGiveGenmsgsSums) {
  const KnownSum sums[] = {
      {ros_image_type(), "sensor_msgs/Image",
       "060021388200f6f0f447d0fcd9c64743"},
      {ros_compressed_image_type(), "sensor_msgs/CompressedImage",
       "8f7a12909da2c9d3332d540a0977563f"},
      {ros_camera_info_type(), "sensor_msgs/CameraInfo",
       "c9a58c1b0b154e0e6da7578cb991d214"},
      {ros_biotac_all_type(BiotacLayout::kCurrent), "sr_robot_msgs/BiotacAll",
       "e27dd065f854b80a2d092dd322ddfd40"},
      {ros_biotac_all_type(BiotacLayout::kNoElectrodes),
       "sr_robot_msgs/BiotacAll", "041145aff4cad644e57d22c3a1ad1636"},
      {ros_push_command_type(false), "pushlab_msgs/PushCommand",
       "6b067ad3bed7f77833a7ac10d496b57a"},
      {ros_push_command_type(true), "pushlab_msgs/PushCommand",
       "0471827763b192532a2ad9404635df22"},
  };
  for (const KnownSum& k : sums) {
    SCOPED_TRACE(k.md5sum);
    EXPECT_EQ(k.type.datatype, k.datatype);
    const RosMsgDefinition def(k.type.datatype, k.type.definition, "test");
    EXPECT_EQ(def.md5sum(), k.md5sum);
    EXPECT_EQ(k.type.md5sum, k.md5sum);
  }
}

TEST(RosMessages, FullTextIsGenmsgsConcatenation) {
  // The type's text, then each dependency depth-first in field order after
  // 80 '=' and MSG: pkg/Type; no newline after the last one.
  const std::string& text = ros_camera_info_type().definition;
  const std::string sep = "\n" + std::string(80, '=') + "\n";
  const size_t header = text.find(sep + "MSG: std_msgs/Header\n");
  const size_t roi = text.find(sep + "MSG: sensor_msgs/RegionOfInterest\n");
  ASSERT_NE(header, std::string::npos);
  ASSERT_NE(roi, std::string::npos);
  EXPECT_LT(header, roi);
  EXPECT_EQ(text.substr(header - 22, 22), "\nRegionOfInterest roi\n");
  // The last type's own newline stays; only the added one goes.
  EXPECT_EQ(text.substr(text.size() - 17), "\nbool do_rectify\n");
  EXPECT_EQ(text.find("MSG:", roi + sep.size() + 5), std::string::npos);
}

// A decoded value points into its bytes: both are kept.
struct Decoded {
  std::vector<std::uint8_t> bytes;
  RosValue value;
  const RosValue& operator[](std::string_view name) const {
    return value[name];
  }
  const RosValue* find(std::string_view name) const { return value.find(name); }
};

TEST(RosMessages, FieldDeclaredTwiceIsRefusedWithItsName) {
  // Fields are looked up by name: the second `repeat` would be read as the
  // first, a Header (fuzzing found the push reader reading it as a number).
  try {
    RosMsgDefinition("lab/Push", "Header repeat\nint32 repeat\n",
                     "session.bag:/push");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "session.bag:/push: message definition of lab/Push: "
                 "lab/Push: field 'repeat' is declared twice; expected each "
                 "field name once");
  }
}

Decoded decode(const RosMsgDefinition& def, std::vector<std::uint8_t> bytes) {
  Decoded d{std::move(bytes), {}};
  d.value = decode_ros_message(def, d.bytes.data(), d.bytes.size(), "test");
  return d;
}

void expect_header(const Decoded& v, std::uint32_t seq, long long ns,
                   const char* frame) {
  EXPECT_EQ(v["header"]["seq"].integer(), seq);
  EXPECT_EQ(v["header"]["stamp"].nanoseconds(), ns);
  EXPECT_EQ(v["header"]["frame_id"].text(), frame);
}

TEST(RosMessages, ImagesDecodeToTheirPixels) {
  const RosHeader h{7, 1600000000123456789LL, "camera"};
  cv::Mat1b grey(2, 3);
  for (int i = 0; i < 6; ++i) grey(i / 3, i % 3) = static_cast<uchar>(10 * i);
  const RosMsgDefinition image(ros_image_type().datatype,
                               ros_image_type().definition, "image");
  const Decoded v = decode(image, encode_ros_image(h, grey));
  expect_header(v, 7, 1600000000123456789LL, "camera");
  EXPECT_EQ(v["height"].integer(), 2);
  EXPECT_EQ(v["width"].integer(), 3);
  EXPECT_EQ(v["encoding"].text(), "mono8");
  EXPECT_EQ(v["is_bigendian"].integer(), 0);
  EXPECT_EQ(v["step"].integer(), 3);
  ASSERT_EQ(v["data"].size(), 6u);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(v["data"].number_at(i), 10 * i);

  cv::Mat3b colour(1, 2, cv::Vec3b(1, 2, 3));
  colour(0, 1) = cv::Vec3b(4, 5, 6);
  const Decoded c = decode(image, encode_ros_image(h, colour));
  EXPECT_EQ(c["encoding"].text(), "bgr8");
  EXPECT_EQ(c["step"].integer(), 6);
  ASSERT_EQ(c["data"].size(), 6u);
  EXPECT_EQ(std::memcmp(c["data"].data(), "\1\2\3\4\5\6", 6), 0);

  const RosMsgDefinition compressed(ros_compressed_image_type().datatype,
                                    ros_compressed_image_type().definition,
                                    "compressed");
  const std::vector<std::uint8_t> file{0xFF, 0xD8, 0xFF, 0xD9};
  const Decoded j =
      decode(compressed, encode_ros_compressed_image(h, "jpeg", file));
  expect_header(j, 7, 1600000000123456789LL, "camera");
  EXPECT_EQ(j["format"].text(), "jpeg");
  ASSERT_EQ(j["data"].size(), 4u);
  EXPECT_EQ(j["data"].number_at(1), 0xD8);
}

// An Image message of any encoding, built field by field (header, height,
// width, encoding, is_bigendian, step, data).
Decoded image_message(const RosMsgDefinition& def, const std::string& encoding,
                      int width, int height, int step, bool big_endian,
                      const std::vector<std::uint8_t>& data) {
  RosSerializer s;
  s.u32(0).time_ns(1600000000000000000LL).string("camera");
  s.u32(static_cast<std::uint32_t>(height))
      .u32(static_cast<std::uint32_t>(width));
  s.string(encoding)
      .u8(big_endian ? 1 : 0)
      .u32(static_cast<std::uint32_t>(step));
  s.u8_array(data.data(), data.size());
  return decode(def, s.take());
}

TEST(RosMessages, ImageEncodingsBecomeGreyAndNativePixels) {
  const RosMsgDefinition def(ros_image_type().datatype,
                             ros_image_type().definition, "image");
  // rgb8 with a padded row (step 8 for 2 pixels): grey by OpenCV's weights
  // of (R, G, B) = (30, 60, 90), as cv::cvtColor gives for BGR (90, 60, 30).
  const Decoded rgb = image_message(def, "rgb8", 2, 1, 8, false,
                                    {30, 60, 90, 30, 60, 90, 0, 0});
  const cv::Mat grey = ros_image_to_mat(rgb.value, true, "t");
  cv::Mat expected;
  cv::cvtColor(cv::Mat(1, 2, CV_8UC3, cv::Scalar(90, 60, 30)), expected,
               cv::COLOR_BGR2GRAY);
  ASSERT_EQ(grey.type(), CV_8UC1);
  EXPECT_EQ(grey.at<uchar>(0, 1), expected.at<uchar>(0, 1));
  const cv::Mat native = ros_image_native(rgb.value, "t");
  EXPECT_EQ(native.at<cv::Vec3b>(0, 0), cv::Vec3b(90, 60, 30));  // BGR
  // mono16 big-endian 0x1234: native keeps 16 bits, grey is 0x1234 / 256.
  const Decoded mono16 =
      image_message(def, "mono16", 1, 1, 2, true, {0x12, 0x34});
  const cv::Mat n16 = ros_image_native(mono16.value, "t");
  ASSERT_EQ(n16.type(), CV_16UC1);
  EXPECT_EQ(n16.at<std::uint16_t>(0, 0), 0x1234);
  EXPECT_EQ(ros_image_to_mat(mono16.value, true, "t").at<uchar>(0, 0),
            cvRound(0x1234 / 256.0));
  // A float depth image is not video: exit 2 naming the encoding.
  const Decoded depth =
      image_message(def, "32FC1", 1, 1, 4, false, {0, 0, 128, 63});
  try {
    ros_image_to_mat(depth.value, true, "bag:/depth");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bag:/depth: image encoding '32FC1' "
                                         "cannot be read"),
              std::string::npos)
        << e.what();
  }
  // Data shorter than height x step: named, not read past.
  const Decoded short_data = image_message(def, "mono8", 4, 2, 4, false, {1});
  EXPECT_THROW(ros_image_to_mat(short_data.value, true, "t"), InputError);
}

TEST(RosMessages, CameraInfoHoldsTheCalibration) {
  CameraModel camera;
  camera.width = 320;
  camera.height = 240;
  camera.camera_matrix = cv::Matx33d(300, 0, 158, 0, 301, 121, 0, 0, 1);
  camera.distortion = {-0.11, 0.06, 0.0008, -0.0005, -0.01};
  const RosMsgDefinition def(ros_camera_info_type().datatype,
                             ros_camera_info_type().definition, "info");
  const Decoded v =
      decode(def, encode_ros_camera_info({1, 2000000000LL, "camera"}, camera));
  expect_header(v, 1, 2000000000LL, "camera");
  EXPECT_EQ(v["height"].integer(), 240);
  EXPECT_EQ(v["width"].integer(), 320);
  EXPECT_EQ(v["distortion_model"].text(), "plumb_bob");
  ASSERT_EQ(v["D"].size(), 5u);
  EXPECT_EQ(v["D"].number_at(0), -0.11);
  EXPECT_EQ(v["D"].number_at(4), -0.01);
  const double k[9] = {300, 0, 158, 0, 301, 121, 0, 0, 1};
  const double p[12] = {300, 0, 158, 0, 0, 301, 121, 0, 0, 0, 1, 0};
  for (int i = 0; i < 9; ++i) {
    EXPECT_EQ(v["K"].number_at(i), k[i]) << i;
    EXPECT_EQ(v["R"].number_at(i), i % 4 == 0 ? 1.0 : 0.0) << i;
  }
  for (int i = 0; i < 12; ++i) EXPECT_EQ(v["P"].number_at(i), p[i]) << i;
  EXPECT_EQ(v["binning_x"].integer(), 0);
  EXPECT_EQ(v["roi"]["width"].integer(), 0);
  EXPECT_EQ(v["roi"]["do_rectify"].integer(), 0);

  camera.distortion = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8};
  const Decoded r = decode(def, encode_ros_camera_info({}, camera));
  EXPECT_EQ(r["distortion_model"].text(), "rational_polynomial");
  ASSERT_EQ(r["D"].size(), 8u);
  EXPECT_EQ(r["D"].number_at(7), 0.8);
  camera.distortion = {0.1, 0.2, 0.3, 0.4};
  EXPECT_THROW(encode_ros_camera_info({}, camera), std::invalid_argument);
}

TEST(RosMessages, BiotacAllOfEitherLayout) {
  for (BiotacLayout layout :
       {BiotacLayout::kCurrent, BiotacLayout::kNoElectrodes}) {
    const bool electrodes = layout == BiotacLayout::kCurrent;
    SCOPED_TRACE(electrodes);
    std::array<BiotacReading, 5> tactiles;
    for (int k = 0; k < 5; ++k) {
      tactiles[k] =
          generated_biotac(static_cast<std::int16_t>(1800 + k), layout);
    }
    tactiles[4].pdc = -3;  // int16 is signed
    const RosMsgDefinition def(ros_biotac_all_type(layout).datatype,
                               ros_biotac_all_type(layout).definition, "tac");
    const Decoded v = decode(
        def,
        encode_ros_biotac_all({9, 5000000000LL, "rh_palm"}, tactiles, layout));
    expect_header(v, 9, 5000000000LL, "rh_palm");
    ASSERT_EQ(v["tactiles"].size(), 5u);
    for (int k = 0; k < 5; ++k) {
      const RosValue& b = v["tactiles"].element(k);
      EXPECT_EQ(b["pdc"].integer(), k < 4 ? 1800 + k : -3);
      EXPECT_EQ(b["pac0"].integer(), 2048);
      EXPECT_EQ(b["pac1"].integer(), 2047);
      EXPECT_EQ(b["tac"].integer(), 2040);
      EXPECT_EQ(b["tdc"].integer(), 2800);
      ASSERT_EQ(b.find("electrodes") != nullptr, electrodes);
      if (electrodes) {
        ASSERT_EQ(b["electrodes"].size(), 19u);
        EXPECT_EQ(b["electrodes"].number_at(0), 3000);
        EXPECT_EQ(b["electrodes"].number_at(18), 3180);
      }
    }
  }
}

TEST(RosMessages, PushCommandCarriesPushesCsvColumns) {
  PushCommand push;
  push.push_id = 12;
  push.theta_deg = -60;
  push.alpha_deg = -45.5;
  push.distance_mm = 8;
  push.sequence = 2;
  push.repeat = 3;
  push.label = "b";
  for (bool spring : {false, true}) {
    SCOPED_TRACE(spring);
    if (spring) push.spring_disp_mm = 1.832;
    const RosMsgDefinition def(ros_push_command_type(spring).datatype,
                               ros_push_command_type(spring).definition,
                               "push");
    const Decoded v = decode(
        def, encode_ros_push_command({4, 1600000002000000000LL, ""}, push));
    expect_header(v, 4, 1600000002000000000LL, "");
    EXPECT_EQ(v["push_id"].integer(), 12);
    EXPECT_EQ(v["theta_deg"].number(), -60);
    EXPECT_EQ(v["alpha_deg"].number(), -45.5);
    EXPECT_EQ(v["distance_mm"].number(), 8);
    EXPECT_EQ(v["sequence"].integer(), 2);
    EXPECT_EQ(v["repeat"].integer(), 3);
    EXPECT_EQ(v["label"].text(), "b");
    ASSERT_EQ(v.find("spring_disp_mm") != nullptr, spring);
    if (spring) {
      EXPECT_EQ(v["spring_disp_mm"].number(), 1.832);
    }
  }
  push.repeat.reset();
  EXPECT_THROW(encode_ros_push_command({}, push), std::invalid_argument);
}

}  // namespace
}  // namespace pushlab
