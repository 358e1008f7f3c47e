// A ROS 1 bag (lib/io/bag_reader.cc: rosbag_storage for an indexed bag,
// pushlab's record scan for one without a usable index), and every topic
// read by the reader a session would use for its type.
#include <opencv2/core.hpp>
#include <optional>

#include "fuzz_target.h"
#include "pushlab/io/bag_frames.h"
#include "pushlab/io/bag_reader.h"
#include "pushlab/io/bag_streams.h"
#include "pushlab/io/input_error.h"

namespace {

void read_topic(pushlab::BagReader& bag, const std::string& path,
                const pushlab::BagTopic& topic) {
  pushlab::bag_topic_rate(topic);
  const std::string& type = topic.datatype;
  if (type == "sensor_msgs/CameraInfo") {
    pushlab::read_bag_camera(bag, topic.topic);
  } else if (type == "sr_robot_msgs/BiotacAll") {
    pushlab::StreamClock clock;
    pushlab::read_bag_biotac(bag, topic.topic, {"ff", "mf", "rf", "lf", "th"},
                             "ff", "header", &clock);
  } else if (type == "pushlab_msgs/PushCommand") {
    pushlab::read_bag_pushes(bag, topic.topic, "receive", nullptr);
  } else if (type == "sensor_msgs/Image" ||
             type == "sensor_msgs/CompressedImage") {
    pushlab::BagFrames frames(path, topic.topic, "header", true);
    cv::Mat image;
    double t = 0;
    for (int i = 0; i < 2 && frames.next(&image, &t, true); ++i) {
    }
    frames.clock();
  } else {
    const pushlab::BagDecoder decoder(bag, topic.topic);
    auto cursor = bag.messages({topic.topic});
    pushlab::BagMessage m;
    for (long long i = 0; cursor->next(m); ++i) decoder.decode(m, i);
  }
}

}  // namespace

PUSHLAB_FUZZ_TARGET(bag) {
  const std::string path = pushlab::fuzz::write_fuzz_file("session.bag", bytes);
  pushlab::BagReader bag(path);
  pushlab::bag_topic_list(bag.summary());
  // Each topic is a reader call of its own: one topic's InputError is its
  // answer and the next topic is still read; the first is the bag's answer.
  std::optional<pushlab::InputError> first;
  for (const pushlab::BagTopic& topic : bag.summary().topics) {
    try {
      read_topic(bag, path, topic);
    } catch (const pushlab::InputError& e) {
      if (!first) first = e;
    }
  }
  if (first) throw *first;
}
