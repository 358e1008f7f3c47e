#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <random>
#include <string>
#include <vector>

#include "pushlab/io/bag_writer.h"
#include "pushlab/io/camera_model.h"
#include "pushlab/io/push_log.h"
#include "pushlab/synth/ros_messages.h"

namespace pushlab {

// The topics of a generated session's bag, as a Shadow-hand lab records them.
inline constexpr const char* kBagImageTopic = "/camera/image_raw";
inline constexpr const char* kBagCompressedImageTopic =
    "/camera/image_raw/compressed";
inline constexpr const char* kBagCameraInfoTopic = "/camera/camera_info";
inline constexpr const char* kBagTactileTopic = "/rh/tactile";
inline constexpr const char* kBagPushTopic = "/pushlab/push";

struct SessionBagSettings {
  std::string compression = "lz4";  // none | bz2 | lz4
  std::string image = "raw";        // raw (Image) | jpeg | png (Compressed)
  BiotacLayout biotac_layout = BiotacLayout::kCurrent;
  long long start_ns = 0;  // the ROS time of session time 0
  std::uint64_t seed = 1;  // of the receive latencies
};

// Writes a generated session's streams into a bag: header stamps are the
// session times plus start_ns, receive times the stamps plus a per-stream
// latency with jitter (camera 15-25 ms, tactile 1-3 ms, pushes 0.5-1.5 ms),
// so that the two clocks differ as in a recording. Messages go into the bag
// in receive-time order, as a recorder writes them: tactile and push
// messages are queued first, then written between the frames.
class SessionBagWriter {
 public:
  SessionBagWriter(const std::string& path, const SessionBagSettings& settings,
                   const CameraModel& camera,
                   const std::vector<double>& frame_t);

  BiotacLayout biotac_layout() const { return settings_.biotac_layout; }
  // One BioTac sample at `t` s on the BioTac clock (from start_ns),
  // tactiles in the order ff mf rf lf th.
  void add_tactile(double t, const std::array<BiotacReading, 5>& tactiles);
  // One push command; header.stamp is its t_start.
  void add_push(const PushCommand& push);
  // Frame `index` (in order): its image, then its camera_info.
  void write_frame(long index, const cv::Mat& image);
  // The messages left, then the bag's index.
  void close();

 private:
  struct Queued {
    long long receive_ns;
    const char* topic;
    const RosMessageType* type;
    std::vector<std::uint8_t> bytes;
  };
  long long stamp_ns(double t) const;
  void drain_until(long long receive_ns);

  SessionBagSettings settings_;
  const CameraModel& camera_;
  const std::vector<double>& frame_t_;
  BagWriter bag_;
  std::vector<Queued> queue_;
  size_t next_queued_ = 0;
  bool sorted_ = false;
  std::uint32_t tactile_seq_ = 0;
  std::uint32_t push_seq_ = 0;
  std::mt19937_64 camera_latency_, tactile_latency_, push_latency_;
};

}  // namespace pushlab
