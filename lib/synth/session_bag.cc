#include "pushlab/synth/session_bag.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>

namespace pushlab {
namespace {

// Each stream's latencies come from their own generator, so that they
// neither change nor depend on the session's other draws.
std::mt19937_64 latency_generator(std::uint64_t seed, std::uint64_t stream) {
  return std::mt19937_64(seed ^ (0xD1B54A32D192ED03ULL * stream));
}

long long latency_ns(std::mt19937_64& rng, double low_s, double high_s) {
  std::uniform_real_distribution<double> latency(low_s, high_s);
  return std::llround(latency(rng) * 1e9);
}

}  // namespace

SessionBagWriter::SessionBagWriter(const std::string& path,
                                   const SessionBagSettings& settings,
                                   const CameraModel& camera,
                                   const std::vector<double>& frame_t)
    : settings_(settings),
      camera_(camera),
      frame_t_(frame_t),
      bag_(path, settings.compression),
      camera_latency_(latency_generator(settings.seed, 1)),
      tactile_latency_(latency_generator(settings.seed, 2)),
      push_latency_(latency_generator(settings.seed, 3)) {}

long long SessionBagWriter::stamp_ns(double t) const {
  return settings_.start_ns + std::llround(t * 1e9);
}

void SessionBagWriter::add_tactile(
    double t, const std::array<BiotacReading, 5>& tactiles) {
  const RosHeader header{tactile_seq_++, stamp_ns(t), "rh_palm"};
  queue_.push_back(
      {header.stamp_ns + latency_ns(tactile_latency_, 0.001, 0.003),
       kBagTactileTopic, &ros_biotac_all_type(settings_.biotac_layout),
       encode_ros_biotac_all(header, tactiles, settings_.biotac_layout)});
}

void SessionBagWriter::add_push(const PushCommand& push) {
  const RosHeader header{push_seq_++, stamp_ns(push.t_start), ""};
  queue_.push_back({header.stamp_ns + latency_ns(push_latency_, 0.0005, 0.0015),
                    kBagPushTopic,
                    &ros_push_command_type(push.spring_disp_mm.has_value()),
                    encode_ros_push_command(header, push)});
}

void SessionBagWriter::drain_until(long long receive_ns) {
  if (!sorted_) {
    std::stable_sort(queue_.begin(), queue_.end(),
                     [](const Queued& a, const Queued& b) {
                       return a.receive_ns < b.receive_ns;
                     });
    sorted_ = true;
  }
  for (; next_queued_ < queue_.size() &&
         queue_[next_queued_].receive_ns <= receive_ns;
       ++next_queued_) {
    Queued& q = queue_[next_queued_];
    bag_.write(q.topic, *q.type, q.receive_ns, q.bytes.data(), q.bytes.size());
    q.bytes = {};
  }
}

void SessionBagWriter::write_frame(long index, const cv::Mat& image) {
  // Drivers publish camera_info with every image, with the image's header.
  const RosHeader header{static_cast<std::uint32_t>(index),
                         stamp_ns(frame_t_.at(index)), "camera"};
  const long long image_ns =
      header.stamp_ns + latency_ns(camera_latency_, 0.015, 0.025);
  const long long info_ns = image_ns + 100000;
  std::vector<std::uint8_t> bytes;
  const RosMessageType* type = &ros_image_type();
  const char* topic = kBagImageTopic;
  if (settings_.image == "raw") {
    bytes = encode_ros_image(header, image);
  } else {
    std::vector<std::uint8_t> file;
    const bool jpeg = settings_.image == "jpeg";
    cv::imencode(jpeg ? ".jpg" : ".png", image, file,
                 jpeg ? std::vector<int>{cv::IMWRITE_JPEG_QUALITY, 95}
                      : std::vector<int>{});
    bytes = encode_ros_compressed_image(header, settings_.image, file);
    type = &ros_compressed_image_type();
    topic = kBagCompressedImageTopic;
  }
  drain_until(image_ns);
  bag_.write(topic, *type, image_ns, bytes.data(), bytes.size());
  drain_until(info_ns);
  const std::vector<std::uint8_t> info =
      encode_ros_camera_info(header, camera_);
  bag_.write(kBagCameraInfoTopic, ros_camera_info_type(), info_ns, info.data(),
             info.size());
}

void SessionBagWriter::close() {
  drain_until(std::numeric_limits<long long>::max());
  bag_.close();
}

}  // namespace pushlab
