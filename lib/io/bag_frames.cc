#include "pushlab/io/bag_frames.h"

#include <fmt/format.h>

#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "pushlab/io/input_error.h"

namespace pushlab {
namespace {

struct Encoding {
  const char* name;
  int cv_type;  // of the wire pixels
  int to_gray;  // cvtColor code, -1: none (already one channel)
  int to_bgr;   // cvtColor code, -1: none (already BGR)
};

// ROS names (sensor_msgs/image_encodings.h) and OpenCV's conversions; ROS
// names a Bayer pattern by its first row, OpenCV by the second (cv_bridge).
const Encoding kEncodings[] = {
    {"mono8", CV_8UC1, -1, cv::COLOR_GRAY2BGR},
    {"8UC1", CV_8UC1, -1, cv::COLOR_GRAY2BGR},
    {"mono16", CV_16UC1, -1, cv::COLOR_GRAY2BGR},
    {"16UC1", CV_16UC1, -1, cv::COLOR_GRAY2BGR},
    {"bgr8", CV_8UC3, cv::COLOR_BGR2GRAY, -1},
    {"8UC3", CV_8UC3, cv::COLOR_BGR2GRAY, -1},
    {"rgb8", CV_8UC3, cv::COLOR_RGB2GRAY, cv::COLOR_RGB2BGR},
    {"bgr16", CV_16UC3, cv::COLOR_BGR2GRAY, -1},
    {"rgb16", CV_16UC3, cv::COLOR_RGB2GRAY, cv::COLOR_RGB2BGR},
    {"bgra8", CV_8UC4, cv::COLOR_BGRA2GRAY, cv::COLOR_BGRA2BGR},
    {"rgba8", CV_8UC4, cv::COLOR_RGBA2GRAY, cv::COLOR_RGBA2BGR},
    {"bayer_rggb8", CV_8UC1, cv::COLOR_BayerBG2GRAY, cv::COLOR_BayerBG2BGR},
    {"bayer_bggr8", CV_8UC1, cv::COLOR_BayerRG2GRAY, cv::COLOR_BayerRG2BGR},
    {"bayer_gbrg8", CV_8UC1, cv::COLOR_BayerGR2GRAY, cv::COLOR_BayerGR2BGR},
    {"bayer_grbg8", CV_8UC1, cv::COLOR_BayerGB2GRAY, cv::COLOR_BayerGB2BGR},
    {"bayer_rggb16", CV_16UC1, cv::COLOR_BayerBG2GRAY, cv::COLOR_BayerBG2BGR},
    {"bayer_bggr16", CV_16UC1, cv::COLOR_BayerRG2GRAY, cv::COLOR_BayerRG2BGR},
    {"bayer_gbrg16", CV_16UC1, cv::COLOR_BayerGR2GRAY, cv::COLOR_BayerGR2BGR},
    {"bayer_grbg16", CV_16UC1, cv::COLOR_BayerGB2GRAY, cv::COLOR_BayerGB2BGR},
    {"yuv422", CV_8UC2, cv::COLOR_YUV2GRAY_UYVY, cv::COLOR_YUV2BGR_UYVY},
    {"uyvy", CV_8UC2, cv::COLOR_YUV2GRAY_UYVY, cv::COLOR_YUV2BGR_UYVY},
    {"yuv422_yuy2", CV_8UC2, cv::COLOR_YUV2GRAY_YUY2, cv::COLOR_YUV2BGR_YUY2},
    {"yuyv", CV_8UC2, cv::COLOR_YUV2GRAY_YUY2, cv::COLOR_YUV2BGR_YUY2},
};

}  // namespace

namespace {

struct Wire {
  const Encoding* encoding;
  cv::Mat pixels;  // a view of the message's bytes, native byte order
};

Wire wire_pixels(const RosValue& image, const std::string& where) {
  const std::string encoding(bag_field(image, "encoding", where).text());
  const Encoding* e = nullptr;
  for (const Encoding& candidate : kEncodings) {
    if (encoding == candidate.name) e = &candidate;
  }
  if (!e) {
    std::string known;
    for (const Encoding& k : kEncodings) known += std::string(" ") + k.name;
    throw_in_file(where, fmt::format("image encoding '{}' cannot be read; "
                                     "expected one of:{}",
                                     encoding, known));
  }
  const int width =
      static_cast<int>(bag_field(image, "width", where).integer());
  const int height =
      static_cast<int>(bag_field(image, "height", where).integer());
  const size_t step =
      static_cast<size_t>(bag_field(image, "step", where).integer());
  const RosValue& data = bag_field(image, "data", where);
  const size_t row_bytes =
      static_cast<size_t>(width) * CV_ELEM_SIZE(e->cv_type);
  if (width <= 0 || height <= 0 || step < row_bytes ||
      data.byte_size() < step * static_cast<size_t>(height - 1) + row_bytes) {
    throw_in_file(where, fmt::format("image {}x{} {} with step {} needs {} "
                                     "bytes, the message has {}",
                                     width, height, encoding, step,
                                     step * static_cast<size_t>(height),
                                     data.byte_size()));
  }
  Wire w{e, cv::Mat(height, width, e->cv_type,
                    const_cast<std::uint8_t*>(data.data()), step)};
  if (CV_MAT_DEPTH(e->cv_type) == CV_16U &&
      bag_field(image, "is_bigendian", where).integer() != 0) {
    w.pixels = w.pixels.clone();
    for (int r = 0; r < w.pixels.rows; ++r) {
      auto* p = w.pixels.ptr<std::uint16_t>(r);
      for (int c = 0; c < w.pixels.cols * w.pixels.channels(); ++c) {
        p[c] = static_cast<std::uint16_t>((p[c] >> 8) | (p[c] << 8));
      }
    }
  }
  return w;
}

}  // namespace

cv::Mat ros_image_native(const RosValue& image, const std::string& where) {
  const Wire w = wire_pixels(image, where);
  const std::string name = w.encoding->name;
  cv::Mat out;
  if (w.pixels.channels() == 1 && name.rfind("bayer_", 0) != 0) {
    out = w.pixels.clone();
  } else if (name == "bgr8" || name == "8UC3" || name == "bgr16" ||
             name == "bgra8") {
    out = w.pixels.clone();
  } else if (name == "rgb8" || name == "rgb16") {
    cv::cvtColor(w.pixels, out, cv::COLOR_RGB2BGR);
  } else if (name == "rgba8") {
    cv::cvtColor(w.pixels, out, cv::COLOR_RGBA2BGRA);
  } else {
    cv::cvtColor(w.pixels, out, w.encoding->to_bgr);
    if (out.depth() == CV_16U) out.convertTo(out, CV_8U, 1.0 / 256);
  }
  return out;
}

cv::Mat ros_image_to_mat(const RosValue& image, bool gray,
                         const std::string& where) {
  const Wire w = wire_pixels(image, where);
  const Encoding* e = w.encoding;
  const std::string encoding = e->name;
  const cv::Mat& wire = w.pixels;
  cv::Mat pixels = wire;
  if (CV_MAT_DEPTH(e->cv_type) == CV_16U) {
    const cv::Mat& native = wire;
    // Bayer demosaicing wants its 16-bit input; everything else is
    // scaled first.
    if (encoding.rfind("bayer_", 0) == 0) {
      cv::Mat out;
      cv::cvtColor(native, out, gray ? e->to_gray : e->to_bgr);
      out.convertTo(out, CV_8U, 1.0 / 256);
      return out;
    }
    native.convertTo(pixels, CV_MAKETYPE(CV_8U, wire.channels()), 1.0 / 256);
  }
  cv::Mat out;
  const int code = gray ? e->to_gray : e->to_bgr;
  if (code < 0) {
    out = pixels.clone();
  } else {
    cv::cvtColor(pixels, out, code);
  }
  return out;
}

BagFrames::BagFrames(const std::string& bag_path, const std::string& topic,
                     const std::string& time, bool gray)
    : bag_(std::make_unique<BagReader>(bag_path)),
      topic_(topic),
      time_(time),
      where_(bag_stream_name(bag_path, topic)),
      gray_(gray) {
  const BagTopic& t = bag_->require_topic(topic, "video.topic");
  if (t.datatype == "sensor_msgs/CompressedImage") {
    compressed_ = true;
  } else if (t.datatype != "sensor_msgs/Image") {
    throw_in_file(where_, fmt::format("message type {} cannot be read as "
                                      "video (named by session.yaml key "
                                      "'video.topic'); expected "
                                      "sensor_msgs/Image or "
                                      "sensor_msgs/CompressedImage",
                                      t.datatype));
  }
  count_ = t.messages;
  decoder_ = std::make_unique<BagDecoder>(*bag_, topic);
  cursor_ = bag_->messages({topic});
}

BagFrames::~BagFrames() = default;

bool BagFrames::next(cv::Mat* image, double* t, bool decode) {
  BagMessage m;
  if (!cursor_->next(m)) return false;
  const std::string where = fmt::format("{} (message {})", where_, index_);
  const RosValue msg = decoder_->decode(m, index_);
  *t = ros_seconds(message_time_ns(msg, m, time_, where_, index_));
  if (const RosValue* stamp = header_stamp(msg)) {
    lags_.add(m.receive_ns, stamp->nanoseconds());
  }
  ++index_;
  if (!decode) {
    image->release();
    return true;
  }
  if (!compressed_) {
    *image = ros_image_to_mat(msg, gray_, where);
    return true;
  }
  const std::string format(bag_field(msg, "format", where).text());
  if (format.find("compressedDepth") != std::string::npos) {
    throw_in_file(where, fmt::format("CompressedImage format '{}' (a depth "
                                     "image) cannot be read as video; "
                                     "expected jpeg or png",
                                     format));
  }
  const RosValue& data = bag_field(msg, "data", where);
  const cv::Mat bytes(1, static_cast<int>(data.byte_size()), CV_8UC1,
                      const_cast<std::uint8_t*>(data.data()));
  cv::Mat decoded;
  try {
    decoded =
        cv::imdecode(bytes, gray_ ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
  } catch (const cv::Exception&) {
    decoded.release();
  }
  if (decoded.empty()) {
    throw_in_file(where, fmt::format("CompressedImage ({}, {} bytes) does "
                                     "not decode; expected JPEG or PNG data",
                                     format, data.byte_size()));
  }
  *image = decoded;
  return true;
}

bool BagFrames::skip() {
  if (!cursor_->skip()) return false;
  ++index_;
  return true;
}

StreamClock BagFrames::clock() const {
  StreamClock c;
  c.stream = "video";
  c.topic = topic_;
  c.used = time_;
  c.messages = index_;
  lags_.fill(c);
  return c;
}

}  // namespace pushlab
