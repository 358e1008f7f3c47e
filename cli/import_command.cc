// pushlab import BAG -o SESSION: a plain session directory from a ROS bag,
// for those who want files on disk (docs/session-format.md, "Sessions as
// ROS bags"). Compressed frames keep their own bytes, raw ones are stored
// losslessly as PNG; biotac.csv is the native form with every field the
// messages have.

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cstdint>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "command.h"
#include "pushlab/io/bag_frames.h"
#include "pushlab/io/bag_reader.h"
#include "pushlab/io/bag_streams.h"
#include "pushlab/io/camera_model.h"
#include "pushlab/io/csv_writer.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/output_dir.h"
#include "pushlab/io/progress.h"
#include "pushlab/io/provenance.h"
#include "pushlab/io/ros_message.h"
#include "pushlab/io/session_manifest.h"
#include "usage_error.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

struct ImportArgs {
  std::string bag, out, time = "header";
  std::string video_topic, camera_topic, biotac_topic, pushes_topic;
  std::vector<std::string> fingers{"ff", "mf", "rf", "lf", "th"};
  std::string experiment, manipulation, push_finger;
  int tag_id = -1;
  double tag_size = 0;
  CommonOptions common;
};

// The topic of one of `types`: the one given (of such a type), else the
// only such topic.
std::string pick_topic(const BagReader& bag, const std::string& given,
                       const std::vector<std::string>& types,
                       const std::string& option, bool required) {
  const std::string wanted = fmt::format("{}", fmt::join(types, " or "));
  if (!given.empty()) {
    const BagTopic& t = bag.require_topic(given, option);
    if (!types.empty() &&
        std::find(types.begin(), types.end(), t.datatype) == types.end()) {
      throw UsageError(fmt::format("{} {}: its type is {}; expected {}", option,
                                   given, t.datatype, wanted));
    }
    return given;
  }
  std::vector<std::string> found;
  for (const BagTopic& t : bag.summary().topics) {
    if (std::find(types.begin(), types.end(), t.datatype) != types.end()) {
      found.push_back(t.topic);
    }
  }
  if (found.size() == 1) return found[0];
  if (found.empty() && !required) return "";
  if (found.empty()) {
    throw InputError(
        fmt::format("{}: no topic of type {}, which a session "
                    "needs; the bag's topics are:{}",
                    bag.summary().path, wanted, bag_topic_list(bag.summary())));
  }
  throw UsageError(
      fmt::format("{}: {} topics of type {} ({}); choose one "
                  "with {}",
                  bag.summary().path, found.size(), wanted,
                  fmt::join(found, ", "), option));
}

// The push log's topic: the one given, else the only topic whose messages
// have the fields of a push command.
std::string pick_push_topic(BagReader& bag, const std::string& given) {
  if (!given.empty())
    return pick_topic(bag, given, {}, "--pushes-topic", false);
  std::vector<std::string> found;
  for (const BagTopic& t : bag.summary().topics) {
    const auto connections = bag.connections(t.topic);
    if (connections.empty()) continue;
    const BagConnection* c = connections.front();
    try {
      const RosMsgDefinition def(c->datatype, c->message_definition, t.topic);
      if (def.root().field("theta_deg") && def.root().field("alpha_deg") &&
          def.root().field("distance_mm") && def.root().field("push_id")) {
        found.push_back(t.topic);
      }
    } catch (const InputError&) {
      // A definition that does not parse is no push topic.
    }
  }
  if (found.size() > 1) {
    throw UsageError(
        fmt::format("{}: {} topics of push commands ({}); "
                    "choose one with --pushes-topic",
                    bag.summary().path, found.size(), fmt::join(found, ", ")));
  }
  return found.empty() ? "" : found[0];
}

// Frames and video_timestamps.csv; returns the frame count.
long import_frames(BagReader& bag, const std::string& topic,
                   const std::string& time, OutputDir& out, bool quiet) {
  const BagTopic& t = bag.require_topic(topic, "--video-topic");
  const bool compressed = t.datatype == "sensor_msgs/CompressedImage";
  const BagDecoder decoder(bag, topic);
  const std::string& where = decoder.where();
  CsvWriter times({"frame", "t"});
  Progress progress("import", static_cast<long>(t.messages), !quiet);
  auto cursor = bag.messages({topic});
  BagMessage m;
  long index = 0;
  for (; cursor->next(m); ++index) {
    const std::string at = fmt::format("{} (message {})", where, index);
    const RosValue msg = decoder.decode(m, index);
    const long long t_ns = message_time_ns(msg, m, time, where, index);
    times.cell(static_cast<long long>(index)).cell(ros_seconds(t_ns));
    times.end_row();
    if (compressed) {
      const std::string format(msg["format"].text());
      const bool png = format.find("png") != std::string::npos;
      const RosValue& data = msg["data"];
      // Through OutputDir, which checks the whole file reached the disk
      // (cv::imwrite and an unclosed stream say nothing on a full disk).
      out.write_text(
          fmt::format("frames/{:06d}.{}", index, png ? "png" : "jpg"),
          std::string(reinterpret_cast<const char*>(data.data()),
                      data.byte_size()));
    } else {
      const cv::Mat pixels = ros_image_native(msg, at);
      std::vector<std::uint8_t> encoded;
      if (!cv::imencode(".png", pixels, encoded)) {
        throw InputError(
            fmt::format("{}: its pixels cannot be encoded as a PNG image", at));
      }
      out.write_text(fmt::format("frames/{:06d}.png", index),
                     std::string(encoded.begin(), encoded.end()));
    }
    progress.update(index + 1);
  }
  progress.finish();
  out.write_text("video_timestamps.csv", times.text());
  return index;
}

// Native biotac.csv: t, then per finger its PDC and every other field.
std::string biotac_csv(const BiotacLog& log,
                       const std::vector<std::string>& fingers) {
  std::vector<std::string> header{"t"};
  std::vector<const std::vector<double>*> columns;
  for (const std::string& f : fingers) {
    const auto pdc = log.pdc.find(f);
    if (pdc == log.pdc.end()) continue;
    header.push_back(f + "_pdc");
    columns.push_back(&pdc->second);
    // Message order: pac*, pdc, tac, tdc, then the electrodes by number.
    std::vector<std::pair<std::string, const std::vector<double>*>> extra;
    for (const auto& [name, values] : log.extra) {
      if (name.rfind(f + "_", 0) == 0) extra.push_back({name, &values});
    }
    std::sort(extra.begin(), extra.end(), [&](const auto& a, const auto& b) {
      const auto key = [&](const std::string& n) {
        const std::string rest = n.substr(f.size() + 1);
        const bool electrode =
            rest[0] == 'e' && rest.size() > 1 &&
            std::isdigit(static_cast<unsigned char>(rest[1]));
        return std::make_tuple(electrode,
                               electrode ? std::stoi(rest.substr(1)) : 0, rest);
      };
      return key(a.first) < key(b.first);
    });
    for (const auto& [name, values] : extra) {
      header.push_back(name);
      columns.push_back(values);
    }
  }
  CsvWriter csv(header);
  for (size_t i = 0; i < log.t.size(); ++i) {
    csv.cell(log.t[i]);
    for (const auto* c : columns) csv.cell((*c)[i]);
    csv.end_row();
  }
  return csv.text();
}

std::string pushes_csv(const PushLog& log) {
  std::vector<std::string> header{"push_id",   "t_start",     "theta_deg",
                                  "alpha_deg", "distance_mm", "sequence"};
  bool spring = false, repeat = false;
  for (const auto& p : log.pushes) {
    spring = spring || p.spring_disp_mm;
    repeat = repeat || p.repeat;
  }
  if (repeat) header.push_back("repeat");
  header.push_back("label");
  if (spring) header.push_back("spring_disp_mm");
  for (const auto& c : log.carried_columns) header.push_back(c);
  CsvWriter csv(header);
  for (const PushCommand& p : log.pushes) {
    csv.cell(p.push_id).cell(p.t_start).cell(p.theta_deg).cell(p.alpha_deg);
    csv.cell(p.distance_mm).cell(p.sequence);
    if (repeat) {
      csv.cell(p.repeat ? std::to_string(*p.repeat) : std::string());
    }
    csv.cell(p.label);
    if (spring) csv.cell(p.spring_disp_mm);
    for (const auto& v : p.carried) csv.cell(v);
    csv.end_row();
  }
  return csv.text();
}

// The manifest, with what the bag cannot say left for the user to fill
// in: such a key is commented out with TODO, so that every command names
// it until it is given.
std::string manifest_text(const OutputDir& out, const ImportArgs& a,
                          const std::string& name, bool pushes,
                          std::vector<std::string>* todo) {
  SessionManifest m;
  m.name = name;
  m.experiment = a.experiment.empty() ? "other" : a.experiment;
  m.manipulation = a.manipulation.empty() ? "yaw" : a.manipulation;
  m.push_finger = a.push_finger.empty() ? "ff" : a.push_finger;
  m.support_model = "single";
  m.video.file = "frames";
  m.video.timestamps = "video_timestamps.csv";
  m.tag.id = std::max(a.tag_id, 0);
  m.tag.size_m = a.tag_size > 0 ? a.tag_size : 0.04;
  m.biotac.fingers = a.fingers;
  const fs::path tmp = out.staging() / ".session.yaml";
  write_session_manifest(tmp.string(), m);
  std::ifstream in(tmp);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  fs::remove(tmp);
  // `key: value` becomes `# key: TODO (what to give)`.
  const auto comment = [&](const std::string& line, const std::string& what,
                           const std::string& hint) {
    const size_t at = text.find(line + "\n");
    if (at == std::string::npos) return;
    const size_t indent = line.find_first_not_of(' ');
    const std::string key = line.substr(0, line.find(':'));
    text.replace(at, line.size(),
                 key.substr(0, indent) + "# " + key.substr(indent) +
                     ": TODO (" + hint + ")");
    todo->push_back(what);
  };
  if (a.experiment.empty()) {
    comment("experiment: other", "experiment",
            fmt::format("{}", fmt::join(experiment_types(), " | ")));
  }
  if (a.manipulation.empty()) {
    comment("manipulation: yaw", "manipulation", "yaw | pitch");
  }
  if (a.push_finger.empty()) {
    comment("push_finger: ff", "push_finger", "th | ff | mf | rf | lf");
  }
  if (a.tag_id < 0) comment("  id: 0", "tag.id", "the object's tag id");
  if (a.tag_size <= 0) {
    comment("  size_m: 0.04", "tag.size_m", "black-border edge length, m");
  }
  if (!pushes) todo->push_back("pushes.csv (the bag has no push topic)");
  // Settings with a default that the bag cannot confirm: marked, not
  // removed, since the default may well be right.
  const auto check = [&](const std::string& line, const std::string& what) {
    const size_t at = text.find(line + "\n");
    if (at == std::string::npos) return;
    text.insert(at + line.size(), "  # CHECK: " + what);
  };
  check("support_model: single", "single | hybrid | enhanced | virtual-frame");
  check("  object_offset_m: [0, 0, 0]", "object centre in the tag frame, m");
  check("  samples_s: [0, 1.7, 3.5, 7]",
        "the thesis's timing; shorter pushes need their own");
  return text;
}

int run_import(const ImportArgs& a) {
  std::error_code ec;
  if (std::filesystem::is_directory(a.bag, ec)) {
    throw UsageError(a.bag +
                     ": a directory; expected a ROS bag file (a "
                     "session directory is read as it is, without import)");
  }
  if (a.time != "header" && a.time != "receive") {
    throw UsageError("--time: expected header or receive, got '" + a.time +
                     "'");
  }
  Provenance provenance("import", command_line());
  BagReader bag(a.bag);
  for (const auto& w : bag.summary().warnings) spdlog::warn("{}", w);
  const std::string video = pick_topic(
      bag, a.video_topic, {"sensor_msgs/Image", "sensor_msgs/CompressedImage"},
      "--video-topic", true);
  const std::string camera = pick_topic(
      bag, a.camera_topic, {"sensor_msgs/CameraInfo"}, "--camera-topic", false);
  const std::string biotac = pick_topic(
      bag, a.biotac_topic, {"sr_robot_msgs/BiotacAll"}, "--biotac-topic", true);
  const std::string pushes = pick_push_topic(bag, a.pushes_topic);

  OutputDir out(a.out);
  const long frames = import_frames(bag, video, a.time, out, a.common.quiet);
  if (!camera.empty()) {
    write_camera_model(out.path("camera.yaml").string(),
                       read_bag_camera(bag, camera), CameraFileForm::kRos);
  }
  const BiotacLog log = read_bag_biotac(bag, biotac, a.fingers,
                                        a.fingers.front(), a.time, nullptr);
  out.write_text("biotac.csv", biotac_csv(log, a.fingers));
  if (!pushes.empty()) {
    out.write_text("pushes.csv",
                   pushes_csv(read_bag_pushes(bag, pushes, a.time, nullptr)));
  }
  std::vector<std::string> todo;
  if (camera.empty()) todo.push_back("camera.yaml (the bag has no CameraInfo)");
  out.write_text("session.yaml",
                 manifest_text(out, a, fs::path(a.out).filename().string(),
                               !pushes.empty(), &todo));
  provenance.add_input(a.bag);
  provenance.set_option("time", a.time);
  provenance.set_option("video_topic", video);
  provenance.set_option("camera_topic", camera);
  provenance.set_option("biotac_topic", biotac);
  provenance.set_option("pushes_topic", pushes);
  out.write_text("provenance.json", provenance.dump());
  out.commit();
  if (!a.common.quiet) {
    fmt::print("import: {} frames of {}, {} BioTac samples of {}{} -> {}\n",
               frames, video, log.t.size(), biotac,
               pushes.empty() ? "" : ", pushes of " + pushes, a.out);
    if (!todo.empty()) {
      fmt::print("to complete in {}/session.yaml: {}\n", a.out,
                 fmt::join(todo, ", "));
    }
    fmt::print(
        "to check there (# CHECK): support_model, spring_finger, "
        "tag.object_offset_m, timing\n");
  }
  return 0;
}

}  // namespace

std::function<int()> setup_import_command(CLI::App& sub) {
  auto a = std::make_shared<ImportArgs>();
  sub.add_option("bag", a->bag, "ROS 1 bag (format 2.0)")->required();
  sub.add_option("-o,--out", a->out, "Session directory to write")->required();
  sub.add_option("--time", a->time,
                 "Frame and sample times: header (each message's "
                 "header.stamp) or receive (the bag's record time)")
      ->capture_default_str();
  sub.add_option("--video-topic", a->video_topic,
                 "sensor_msgs/Image or CompressedImage topic (default: the "
                 "only one)");
  sub.add_option("--camera-topic", a->camera_topic,
                 "sensor_msgs/CameraInfo topic (default: the only one)");
  sub.add_option("--biotac-topic", a->biotac_topic,
                 "sr_robot_msgs/BiotacAll topic (default: the only one)");
  sub.add_option("--pushes-topic", a->pushes_topic,
                 "Topic of push commands (fields named as pushes.csv's "
                 "columns); else write pushes.csv yourself");
  sub.add_option("--fingers", a->fingers,
                 "Finger of tactiles[k], in order (Shadow hand: ff mf rf lf "
                 "th)")
      ->capture_default_str();
  sub.add_option("--experiment", a->experiment, "session.yaml experiment")
      ->check(CLI::IsMember(experiment_types()));
  sub.add_option("--manipulation", a->manipulation, "yaw or pitch")
      ->check(CLI::IsMember({"yaw", "pitch"}));
  sub.add_option("--push-finger", a->push_finger, "session.yaml push_finger")
      ->check(CLI::IsMember(finger_names()));
  sub.add_option("--tag-id", a->tag_id, "The object's tag id")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--tag-size", a->tag_size,
                 "The tag's black-border edge length, m")
      ->check(CLI::PositiveNumber);
  add_common_options(sub, a->common);
  return [a] { return run_import(*a); };
}

}  // namespace pushlab
