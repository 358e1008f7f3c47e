#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pushlab/io/bag_reader.h"
#include "pushlab/io/biotac_log.h"
#include "pushlab/io/camera_model.h"
#include "pushlab/io/push_log.h"
#include "pushlab/io/ros_message.h"

namespace pushlab {

// Which clock a stream's times came from, and how far the other one was:
// lag = receive time - header.stamp over the stream's messages.
struct StreamClock {
  std::string stream;  // video | biotac | pushes | camera
  std::string topic;
  std::string used;  // header | receive
  long long messages = 0;
  std::optional<double> lag_median_ms;  // none: the messages have no header
  std::optional<double> lag_min_ms;
  std::optional<double> lag_max_ms;
};

// Accumulates a stream's lags for StreamClock.
class LagStats {
 public:
  void add(long long receive_ns, long long stamp_ns);
  void fill(StreamClock& clock) const;

 private:
  std::vector<double> lags_ms_;
};

// ROS time in seconds as sec + nsec * 1e-9: the double nearest a stamp
// written from a decimal time, which ns * 1e-9 is not always.
double ros_seconds(long long ns);

// "BAG:TOPIC", how messages name a stream of a bag.
std::string bag_stream_name(const std::string& bag, const std::string& topic);

// Decodes a topic's messages by the definition each connection stored
// (a topic may have several publishers); errors name "BAG:TOPIC (message i)".
class BagDecoder {
 public:
  BagDecoder(const BagReader& bag, const std::string& topic);
  RosValue decode(const BagMessage& m, long long index) const;
  const std::string& where() const { return where_; }

 private:
  std::string where_;
  std::map<const BagConnection*, std::unique_ptr<RosMsgDefinition>> defs_;
};

// A field the message's standard layout has; InputError naming `where`
// when the stored definition lacks it.
const RosValue& bag_field(const RosValue& v, const char* name,
                          const std::string& where);

// The message's header.stamp when it has one of type time (a stored
// definition may lack it or give it another type), else none.
const RosValue* header_stamp(const RosValue& message);

// The message's time in ns on the clock `time` (header | receive): the
// header's stamp, which must be set (non-zero), or the receive time.
long long message_time_ns(const RosValue& message, const BagMessage& m,
                          const std::string& time, const std::string& where,
                          long long index);

// Each checks the topic's type and names bag, topic and message index in
// its errors (InputError).
CameraModel read_bag_camera(BagReader& bag, const std::string& topic);
BiotacLog read_bag_biotac(BagReader& bag, const std::string& topic,
                          const std::vector<std::string>& fingers,
                          const std::string& push_finger,
                          const std::string& time, StreamClock* clock);
PushLog read_bag_pushes(BagReader& bag, const std::string& topic,
                        const std::string& time, StreamClock* clock);

}  // namespace pushlab
