#pragma once

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pushlab {

// session.yaml (docs/session-format.md, version 1). Paths are as written in the
// manifest, relative to the session directory.
struct SessionManifest {
  int format_version = 1;
  std::string name;
  std::string experiment;     // repeatability | multi-distance | ...
  std::string manipulation;   // yaw | pitch
  std::string support_model;  // single | hybrid | enhanced | virtual-frame
  std::string push_finger;    // th ff mf rf lf
  // The spring-support finger (not push_finger); its zeroed PDC is spring_pdc.
  std::optional<std::string> spring_finger;
  // Sessions with the same group are compared (enhanced vs virtual-frame).
  std::optional<std::string> group;
  std::array<double, 3> expected_axis{0, 0, -1};
  std::string camera = "camera.yaml";
  // camera: {topic: ...}: the first sensor_msgs/CameraInfo of the bag.
  std::optional<std::string> camera_topic;

  // A ROS 1 bag that streams may come from (`topic` keys below).
  struct Bag {
    std::string file;
    // Stream times: each message's header.stamp, or the bag's receive time.
    std::string time = "header";  // header | receive
  };
  std::optional<Bag> bag;

  struct Video {
    std::string file = "video.mp4";
    std::optional<std::string> timestamps;
    double fps = 30;
    double start_time = 0;
    // sensor_msgs/Image or CompressedImage topic of the bag, instead of file.
    std::optional<std::string> topic;
  } video;

  // One tag of a bundle (apriltag_ros's tag_bundles layout): its pose in
  // the bundle frame.
  struct BundleTag {
    int id = 0;
    double size_m = 0.04;
    std::array<double, 3> position_m{0, 0, 0};
    std::array<double, 4> quaternion{1, 0, 0, 0};  // w x y z, unit
  };

  struct Tag {
    std::string family = "tag36h11";
    int id = 0;
    double size_m = 0.04;
    std::array<double, 3> object_offset_m{0, 0, 0};
    // tag.bundle: several tags at known poses instead of id and size_m; the
    // object frame is the bundle frame shifted by object_offset_m. Empty:
    // the single tag id (a bundle of one at the origin).
    std::vector<BundleTag> bundle;
  } tag;

  struct Biotac {
    std::string file = "biotac.csv";
    double clock_offset_s = 0;
    std::vector<std::string> fingers{"ff", "mf", "rf", "lf", "th"};
    // sr_robot_msgs/BiotacAll topic of the bag, instead of file.
    std::optional<std::string> topic;
    // The time column's unit in a CSV log: s | ms | us | ns; none: seconds.
    std::optional<std::string> time_unit;
    // biotac.columns in the order written: native name ("t", "ff_pdc",
    // "ff_pac") -> the file's column, or a pattern with one `*` standing for
    // the number of a numbered family ("pac*"). Empty: native names.
    std::vector<std::pair<std::string, std::string>> columns;
  } biotac;

  std::string pushes = "pushes.csv";
  // pushes: {topic: ...}: one message per push command, from the bag.
  std::optional<std::string> pushes_topic;

  struct Timing {
    std::array<double, 2> baseline_s{-0.3, 0.0};
    std::array<double, 4> samples_s{0.0, 1.7, 3.5, 7.0};
    std::array<double, 2> window_s{0.0, 7.0};
  } timing;

  std::string notes_yaml;  // the free-form `notes:` node, re-emitted as YAML
};

inline const std::vector<std::string>& experiment_types() {
  static const std::vector<std::string> types{
      "repeatability", "multi-distance",   "multi-direction",
      "density",       "hybrid-direction", "hybrid-distance",
      "robustness",    "enhanced",         "virtual-frame",
      "other"};
  return types;
}

inline const std::vector<std::string>& finger_names() {
  static const std::vector<std::string> fingers{"th", "ff", "mf", "rf", "lf"};
  return fingers;
}

// Reads SESSION_DIR/session.yaml strictly: unknown or misspelt keys, wrong
// types and out-of-range values throw InputError naming file and key.
SessionManifest read_session_manifest(const std::string& session_dir);
// Writes the manifest (every key explicit) to `path`.
void write_session_manifest(const std::string& path,
                            const SessionManifest& manifest);

}  // namespace pushlab
