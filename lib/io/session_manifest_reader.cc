// Strict reader of session.yaml (docs/session-format.md, version 1).
//
// Required: pushlab_session (= 1), experiment, manipulation, push_finger,
// tag.id, tag.size_m, video.file. Everything else has a default:
//   name              the session directory's name
//   support_model     single
//   spring_finger     none (one of th ff mf rf lf other than push_finger;
//                     open_session checks the log has its PDC column)
//   group             none (a non-empty string)
//   expected_axis     [0, 0, -1]
//   camera            camera.yaml
//   video.timestamps  none (t_i = start_time + i / fps)
//   video.fps         30,  video.start_time 0
//   tag.family        tag36h11,  tag.object_offset_m [0, 0, 0]
//   tag.bundle        none; instead of tag.id and tag.size_m, a list of
//                     {id, size, x, y, z, qw, qx, qy, qz} (apriltag_ros's
//                     layout; x y z 0, qw 1, qx qy qz 0 when left out; a
//                     quaternion within 1e-3 of unit length is normalised)
//   biotac.file       biotac.csv, clock_offset_s 0,
//   biotac.fingers    [ff, mf, rf, lf, th] (Shadow hand order)
//   biotac.time_unit  none (seconds), biotac.columns none (native names);
//                     the log's reader matches the columns to the file
//   pushes            pushes.csv
//   bag               none; with it, video, camera, biotac and pushes may
//                     each name a `topic` of the bag instead of a file
//   bag.time          header (each message's header.stamp) | receive
//   timing            baseline_s [-0.3, 0], samples_s [0, 1.7, 3.5, 7],
//                     window_s [0, 7]
// A key given with no value (YAML null) is an error, except `notes`.
// expected_axis must be within 1% of unit length; it is normalised.

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>

#include "pushlab/io/biotac_columns.h"
#include "pushlab/io/csv_reader.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/session_manifest.h"
#include "pushlab/io/yaml_error.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

// Families libapriltag 3 ships.
const std::vector<std::string>& tag_families() {
  static const std::vector<std::string> families{
      "tag36h11",         "tag25h9",        "tag16h5",
      "tagCircle21h7",    "tagCircle49h12", "tagStandard41h12",
      "tagStandard52h13", "tagCustom48h12"};
  return families;
}

const std::vector<std::string>& support_models() {
  static const std::vector<std::string> models{"single", "hybrid", "enhanced",
                                               "virtual-frame"};
  return models;
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items) {
    if (!out.empty()) out += " | ";
    out += item;
  }
  return out;
}

// Walks the YAML tree keeping the file name and dotted key path for messages.
class ManifestParser {
 public:
  explicit ManifestParser(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& key, const YAML::Node& node,
                         const std::string& message) const {
    throw_at_yaml_key(file_, key, node, message);
  }

  // What a node holds, quoted for messages.
  static std::string show(const YAML::Node& node) {
    if (node.IsScalar()) return fmt::format("'{}'", node.Scalar());
    if (node.IsSequence()) return "a list";
    if (node.IsMap()) return "a mapping";
    return "nothing";
  }

  // Checks that `map` is a mapping whose keys are all in `allowed`, without
  // duplicates.
  void check_keys(const YAML::Node& map, const std::string& prefix,
                  const std::vector<std::string>& allowed) const {
    if (!map.IsMap()) {
      fail(prefix.empty() ? "(top level)" : prefix, map,
           fmt::format("expected a mapping, got {}", show(map)));
    }
    std::set<std::string> seen;
    for (const auto& entry : map) {
      const YAML::Node& key_node = entry.first;
      if (!key_node.IsScalar()) {
        fail(prefix.empty() ? "(top level)" : prefix, key_node,
             "expected plain keys");
      }
      const std::string key = key_node.Scalar();
      const std::string path = prefix.empty() ? key : prefix + "." + key;
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        fail(path, key_node,
             fmt::format("unknown key (allowed here: {})",
                         fmt::join(allowed, ", ")));
      }
      if (!seen.insert(key).second) fail(path, key_node, "duplicate key");
    }
  }

  const YAML::Node& require_scalar(const YAML::Node& node,
                                   const std::string& key,
                                   const std::string& what) const {
    if (!node.IsScalar()) {
      fail(key, node, fmt::format("expected {}, got {}", what, show(node)));
    }
    return node;
  }

  std::string text(const YAML::Node& node, const std::string& key) const {
    const std::string value =
        require_scalar(node, key, "a non-empty string").Scalar();
    if (value.empty()) fail(key, node, "expected a non-empty string, got ''");
    return value;
  }

  std::string choice(const YAML::Node& node, const std::string& key,
                     const std::vector<std::string>& allowed) const {
    const std::string what = "one of " + join(allowed);
    const std::string value = require_scalar(node, key, what).Scalar();
    if (std::find(allowed.begin(), allowed.end(), value) == allowed.end()) {
      fail(key, node, fmt::format("expected {}, got '{}'", what, value));
    }
    return value;
  }

  double number(const YAML::Node& node, const std::string& key,
                const char* what = "a finite number") const {
    const auto value =
        parse_finite_double(require_scalar(node, key, what).Scalar());
    if (!value)
      fail(key, node, fmt::format("expected {}, got {}", what, show(node)));
    return *value;
  }

  double positive(const YAML::Node& node, const std::string& key) const {
    const double value = number(node, key, "a positive number");
    if (!(value > 0)) {
      fail(key, node,
           fmt::format("expected a positive number, got {}", show(node)));
    }
    return value;
  }

  long long integer(const YAML::Node& node, const std::string& key) const {
    const double value = number(node, key, "an integer");
    if (value != std::floor(value) || std::fabs(value) > 2.0e9) {
      fail(key, node, fmt::format("expected an integer, got {}", show(node)));
    }
    return static_cast<long long>(value);
  }

  template <size_t N>
  std::array<double, N> numbers(const YAML::Node& node,
                                const std::string& key) const {
    if (!node.IsSequence() || node.size() != N) {
      fail(key, node,
           fmt::format("expected a list of {} numbers, got {}", N,
                       node.IsSequence() ? fmt::format("{} items", node.size())
                                         : show(node)));
    }
    std::array<double, N> out{};
    for (size_t i = 0; i < N; ++i) {
      out[i] = number(node[i], fmt::format("{}[{}]", key, i));
    }
    return out;
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

// `map[key]`, which must be there; `path` names it in the message.
YAML::Node required(const ManifestParser& parser, const YAML::Node& map,
                    const std::string& key, const std::string& path) {
  if (!map[key]) {
    // `pushlab import` leaves such a key as a `# key: TODO` line.
    const std::string leaf = path.substr(path.rfind('.') + 1);
    std::ifstream in(parser.file());
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    parser.fail(path, map,
                text.find("# " + leaf + ": TODO") != std::string::npos
                    ? fmt::format("required key is missing: uncomment the "
                                  "`# {}: TODO` line and give its value",
                                  leaf)
                    : std::string("required key is missing"));
  }
  return map[key];
}

// The top-level scalars and expected_axis, in the order they are checked.
void parse_top_level(const YAML::Node& root, const ManifestParser& parser,
                     const std::string& dir_name, SessionManifest& manifest) {
  manifest.format_version = static_cast<int>(parser.integer(
      required(parser, root, "pushlab_session", "pushlab_session"),
      "pushlab_session"));
  if (manifest.format_version != 1) {
    parser.fail("pushlab_session", root["pushlab_session"],
                fmt::format("expected format version 1, got {}",
                            manifest.format_version));
  }
  manifest.name = root["name"] ? parser.text(root["name"], "name") : dir_name;
  manifest.experiment =
      parser.choice(required(parser, root, "experiment", "experiment"),
                    "experiment", experiment_types());
  manifest.manipulation =
      parser.choice(required(parser, root, "manipulation", "manipulation"),
                    "manipulation", {"yaw", "pitch"});
  manifest.support_model =
      root["support_model"] ? parser.choice(root["support_model"],
                                            "support_model", support_models())
                            : "single";
  manifest.push_finger =
      parser.choice(required(parser, root, "push_finger", "push_finger"),
                    "push_finger", finger_names());
  if (root["spring_finger"]) {
    const YAML::Node node = root["spring_finger"];
    manifest.spring_finger =
        parser.choice(node, "spring_finger", finger_names());
    if (*manifest.spring_finger == manifest.push_finger) {
      parser.fail("spring_finger", node,
                  fmt::format("expected a finger other than push_finger, got "
                              "'{}' for both",
                              manifest.push_finger));
    }
  }
  if (root["group"]) manifest.group = parser.text(root["group"], "group");
  if (root["expected_axis"]) {
    auto axis = parser.numbers<3>(root["expected_axis"], "expected_axis");
    const double norm =
        std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    if (std::fabs(norm - 1.0) > 0.01) {
      parser.fail(
          "expected_axis", root["expected_axis"],
          fmt::format("expected a unit vector, got length {:.6g}", norm));
    }
    for (double& a : axis) a /= norm;
    manifest.expected_axis = axis;
  }
}

// `key: {topic: NAME}` for a stream read from the bag; a scalar is a file.
std::optional<std::string> topic_of(const YAML::Node& node,
                                    const ManifestParser& parser,
                                    const std::string& key) {
  if (!node.IsMap()) return std::nullopt;
  parser.check_keys(node, key, {"topic"});
  return parser.text(required(parser, node, "topic", key + ".topic"),
                     key + ".topic");
}

void parse_bag(const YAML::Node& root, const ManifestParser& parser,
               SessionManifest& m) {
  if (root["bag"]) {
    const YAML::Node bag = root["bag"];
    SessionManifest::Bag out;
    if (bag.IsMap()) {
      parser.check_keys(bag, "bag", {"file", "time"});
      out.file =
          parser.text(required(parser, bag, "file", "bag.file"), "bag.file");
      if (bag["time"]) {
        out.time =
            parser.choice(bag["time"], "bag.time", {"header", "receive"});
      }
    } else {
      out.file = parser.text(bag, "bag");
    }
    m.bag = out;
  }
  if (root["camera"]) {
    m.camera_topic = topic_of(root["camera"], parser, "camera");
    if (!m.camera_topic) m.camera = parser.text(root["camera"], "camera");
  }
  if (root["pushes"]) {
    m.pushes_topic = topic_of(root["pushes"], parser, "pushes");
    if (!m.pushes_topic) m.pushes = parser.text(root["pushes"], "pushes");
  }
  // A topic without a bag to read it from is a manifest error, here.
  const std::pair<const std::optional<std::string>*, const char*> topics[] = {
      {&m.camera_topic, "camera.topic"},
      {&m.video.topic, "video.topic"},
      {&m.biotac.topic, "biotac.topic"},
      {&m.pushes_topic, "pushes.topic"}};
  for (const auto& [topic, key] : topics) {
    if (*topic && !m.bag) {
      parser.fail(key, root,
                  fmt::format("'{}' is a topic of a bag, but session.yaml "
                              "names no bag; expected `bag: FILE.bag`",
                              **topic));
    }
  }
}

void parse_video(const YAML::Node& video, const ManifestParser& parser,
                 SessionManifest::Video& out) {
  parser.check_keys(video, "video",
                    {"file", "timestamps", "fps", "start_time", "topic"});
  if (video["topic"]) {
    // Frames and their times both come from the bag's messages.
    for (const char* key : {"file", "timestamps", "fps", "start_time"}) {
      if (video[key]) {
        parser.fail(std::string("video.") + key, video[key],
                    "not allowed with video.topic: the bag's messages give "
                    "the frames and their times");
      }
    }
    out.topic = parser.text(video["topic"], "video.topic");
    return;
  }
  out.file =
      parser.text(required(parser, video, "file", "video.file"), "video.file");
  if (video["timestamps"]) {
    out.timestamps = parser.text(video["timestamps"], "video.timestamps");
  }
  if (video["fps"]) out.fps = parser.positive(video["fps"], "video.fps");
  if (video["start_time"]) {
    out.start_time = parser.number(video["start_time"], "video.start_time");
  }
}

// tag.bundle[i]: apriltag_ros's layout keys, so a lab's tags.yaml pastes in.
SessionManifest::BundleTag parse_bundle_tag(const YAML::Node& entry,
                                            const ManifestParser& parser,
                                            const std::string& key) {
  parser.check_keys(entry, key,
                    {"id", "size", "x", "y", "z", "qw", "qx", "qy", "qz"});
  SessionManifest::BundleTag out;
  const long long id =
      parser.integer(required(parser, entry, "id", key + ".id"), key + ".id");
  if (id < 0) {
    parser.fail(key + ".id", entry["id"],
                fmt::format("expected a non-negative integer, got {}", id));
  }
  out.id = static_cast<int>(id);
  out.size_m = parser.positive(required(parser, entry, "size", key + ".size"),
                               key + ".size");
  const char* position[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    if (entry[position[i]]) {
      out.position_m[i] =
          parser.number(entry[position[i]], key + "." + position[i]);
    }
  }
  const char* quaternion[] = {"qw", "qx", "qy", "qz"};
  double norm2 = 0;
  for (int i = 0; i < 4; ++i) {
    if (entry[quaternion[i]]) {
      out.quaternion[i] =
          parser.number(entry[quaternion[i]], key + "." + quaternion[i]);
    }
    norm2 += out.quaternion[i] * out.quaternion[i];
  }
  const double norm = std::sqrt(norm2);
  if (std::fabs(norm - 1.0) > 1e-3) {
    const char* given = entry["qw"]   ? "qw"
                        : entry["qx"] ? "qx"
                        : entry["qy"] ? "qy"
                                      : "qz";
    parser.fail(key + "." + given, entry[given],
                fmt::format("expected a unit quaternion (qw qx qy qz), got "
                            "norm {:.6g}",
                            norm));
  }
  // Within rounding of unit length it is kept as written, so that writing
  // and reading again gives the same manifest.
  if (std::fabs(norm - 1.0) > 1e-15) {
    for (double& q : out.quaternion) q /= norm;
  }
  return out;
}

void parse_bundle(const YAML::Node& bundle, const ManifestParser& parser,
                  SessionManifest::Tag& out) {
  if (!bundle.IsSequence() || bundle.size() == 0) {
    parser.fail("tag.bundle", bundle,
                fmt::format("expected a non-empty list of tags ({{id, size, "
                            "x, y, z, qw, qx, qy, qz}}), got {}",
                            ManifestParser::show(bundle)));
  }
  std::set<int> ids;
  for (size_t i = 0; i < bundle.size(); ++i) {
    const std::string key = fmt::format("tag.bundle[{}]", i);
    out.bundle.push_back(parse_bundle_tag(bundle[i], parser, key));
    if (!ids.insert(out.bundle.back().id).second) {
      parser.fail(
          key + ".id", bundle[i]["id"],
          fmt::format("duplicate id {} in the bundle", out.bundle.back().id));
    }
  }
  // The first tag stands for the bundle where one id is shown.
  out.id = out.bundle.front().id;
  out.size_m = out.bundle.front().size_m;
}

void parse_tag(const YAML::Node& tag, const ManifestParser& parser,
               SessionManifest::Tag& out) {
  parser.check_keys(tag, "tag",
                    {"family", "id", "size_m", "object_offset_m", "bundle"});
  if (tag["family"]) {
    out.family = parser.choice(tag["family"], "tag.family", tag_families());
  }
  if (tag["object_offset_m"]) {
    out.object_offset_m =
        parser.numbers<3>(tag["object_offset_m"], "tag.object_offset_m");
  }
  if (tag["bundle"]) {
    for (const char* key : {"id", "size_m"}) {
      if (tag[key]) {
        parser.fail(std::string("tag.") + key, tag[key],
                    "not allowed with tag.bundle: each bundle entry gives its "
                    "own id and size");
      }
    }
    parse_bundle(tag["bundle"], parser, out);
    return;
  }
  const long long id =
      parser.integer(required(parser, tag, "id", "tag.id"), "tag.id");
  if (id < 0) {
    parser.fail("tag.id", tag["id"],
                fmt::format("expected a non-negative integer, got {}", id));
  }
  out.id = static_cast<int>(id);
  out.size_m = parser.positive(required(parser, tag, "size_m", "tag.size_m"),
                               "tag.size_m");
}

// biotac.columns: native name -> the file's column; a `*` pattern only for
// the numbered families, one file column per native name. Whether the
// columns are in the file is the log reader's check.
void parse_biotac_columns(const YAML::Node& columns,
                          const ManifestParser& parser,
                          SessionManifest::Biotac& out) {
  const std::string prefix = "biotac.columns";
  if (!columns.IsMap() || columns.size() == 0) {
    parser.fail(
        prefix, columns,
        fmt::format("expected a mapping of native names to the "
                    "file's columns, such as {{t: timestamp, ff_pdc: "
                    "pdc}}, got {}",
                    columns.IsMap() ? "an empty one" : parser.show(columns)));
  }
  std::map<std::string, std::string> key_of_column;
  for (const auto& entry : columns) {
    if (!entry.first.IsScalar()) {
      parser.fail(prefix, entry.first, "expected plain keys");
    }
    const std::string key = entry.first.Scalar();
    const std::string path = prefix + "." + key;
    const BiotacKey parsed = parse_biotac_key(key);
    if (parsed.kind == BiotacKey::Kind::kUnknown) {
      parser.fail(path, entry.first,
                  fmt::format("unknown native name (allowed here: {})",
                              biotac_keys_allowed()));
    }
    for (const auto& [k, v] : out.columns) {
      if (k == key) parser.fail(path, entry.first, "duplicate key");
    }
    const std::string column = parser.text(entry.second, path);
    const auto stars = std::count(column.begin(), column.end(), '*');
    if (stars > 0 && parsed.kind != BiotacKey::Kind::kFamily) {
      parser.fail(path, entry.second,
                  fmt::format("expected a column name, got the pattern '{}' "
                              "(a `*` is for the numbered families "
                              "<finger>_pac and <finger>_e)",
                              column));
    }
    if (stars > 1 || column == "*") {
      parser.fail(path, entry.second,
                  fmt::format("expected a pattern with one `*` for the "
                              "number and a name around it, such as pac*, "
                              "got '{}'",
                              column));
    }
    if (stars == 0 && parsed.pattern_required) {
      parser.fail(path, entry.second,
                  fmt::format("expected a pattern for the numbered "
                              "electrode columns, such as ele*, got '{}'",
                              column));
    }
    const auto [it, fresh] = key_of_column.emplace(column, key);
    if (!fresh) {
      parser.fail(path, entry.second,
                  fmt::format("column '{}' is mapped by key '{}.{}' too; "
                              "expected one native name per column",
                              column, prefix, it->second));
    }
    out.columns.emplace_back(key, column);
  }
}

void parse_biotac(const YAML::Node& biotac, const ManifestParser& parser,
                  SessionManifest::Biotac& out) {
  parser.check_keys(
      biotac, "biotac",
      {"file", "topic", "clock_offset_s", "fingers", "time_unit", "columns"});
  if (biotac["file"] && biotac["topic"]) {
    parser.fail("biotac.topic", biotac["topic"],
                "expected biotac.file or biotac.topic, not both");
  }
  if (biotac["topic"] && (biotac["time_unit"] || biotac["columns"])) {
    parser.fail(biotac["columns"] ? "biotac.columns" : "biotac.time_unit",
                biotac["topic"],
                "not allowed with biotac.topic: the BiotacAll messages name "
                "their own fields and times");
  }
  if (biotac["time_unit"]) {
    out.time_unit = parser.choice(biotac["time_unit"], "biotac.time_unit",
                                  {"s", "ms", "us", "ns"});
  }
  if (biotac["columns"]) {
    parse_biotac_columns(biotac["columns"], parser, out);
  }
  if (biotac["file"]) out.file = parser.text(biotac["file"], "biotac.file");
  if (biotac["topic"]) out.topic = parser.text(biotac["topic"], "biotac.topic");
  if (biotac["clock_offset_s"]) {
    out.clock_offset_s =
        parser.number(biotac["clock_offset_s"], "biotac.clock_offset_s");
  }
  if (!biotac["fingers"]) return;
  const YAML::Node fingers = biotac["fingers"];
  if (!fingers.IsSequence() || fingers.size() == 0 || fingers.size() > 5) {
    parser.fail("biotac.fingers", fingers,
                fmt::format("expected a list of 1 to 5 finger names, got {}",
                            parser.show(fingers)));
  }
  out.fingers.clear();
  for (size_t i = 0; i < fingers.size(); ++i) {
    const std::string key = fmt::format("biotac.fingers[{}]", i);
    const std::string finger = parser.choice(fingers[i], key, finger_names());
    if (std::find(out.fingers.begin(), out.fingers.end(), finger) !=
        out.fingers.end()) {
      parser.fail(key, fingers[i],
                  fmt::format("finger '{}' listed twice", finger));
    }
    out.fingers.push_back(finger);
  }
}

void parse_timing(const YAML::Node& timing, const ManifestParser& parser,
                  SessionManifest::Timing& out) {
  parser.check_keys(timing, "timing", {"baseline_s", "samples_s", "window_s"});
  if (timing["baseline_s"]) {
    out.baseline_s =
        parser.numbers<2>(timing["baseline_s"], "timing.baseline_s");
  }
  if (timing["samples_s"]) {
    out.samples_s = parser.numbers<4>(timing["samples_s"], "timing.samples_s");
  }
  if (timing["window_s"]) {
    out.window_s = parser.numbers<2>(timing["window_s"], "timing.window_s");
  }
  const auto increasing = [&](const auto& values, const char* key) {
    for (size_t i = 1; i < values.size(); ++i) {
      if (!(values[i] > values[i - 1])) {
        parser.fail(key, timing[std::string(key).substr(7)],
                    "expected strictly increasing values");
      }
    }
  };
  increasing(out.baseline_s, "timing.baseline_s");
  increasing(out.samples_s, "timing.samples_s");
  increasing(out.window_s, "timing.window_s");
}

SessionManifest parse_manifest(const YAML::Node& root,
                               const ManifestParser& parser,
                               const std::string& dir_name) {
  SessionManifest m;
  parser.check_keys(
      root, "",
      {"pushlab_session", "name", "experiment", "manipulation", "support_model",
       "push_finger", "spring_finger", "group", "expected_axis", "bag",
       "camera", "video", "tag", "biotac", "pushes", "timing", "notes"});
  parse_top_level(root, parser, dir_name, m);
  parse_video(required(parser, root, "video", "video"), parser, m.video);
  parse_tag(required(parser, root, "tag", "tag"), parser, m.tag);
  if (root["biotac"]) parse_biotac(root["biotac"], parser, m.biotac);
  parse_bag(root, parser, m);
  if (root["timing"]) parse_timing(root["timing"], parser, m.timing);
  if (root["notes"]) {
    YAML::Emitter out;
    out << root["notes"];
    m.notes_yaml = out.c_str();
  }
  return m;
}

}  // namespace

SessionManifest read_session_manifest(const std::string& session_dir) {
  const fs::path dir(session_dir);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    if (fs::is_regular_file(dir, ec) && dir.extension() == ".bag") {
      throw_in_file(session_dir,
                    "a ROS bag, not a session directory: list it with "
                    "`pushlab info BAG`, name it in a session's session.yaml "
                    "(`bag: FILE`, docs/session-format.md) or write a session "
                    "from it with `pushlab import BAG -o DIR`");
    }
    if (fs::is_regular_file(dir, ec) && dir.filename() == "session.yaml") {
      throw_in_file(
          session_dir,
          fmt::format("a file, not a directory: expected a session "
                      "directory, the one holding session.yaml ({})",
                      dir.parent_path().empty() ? std::string(".")
                                                : dir.parent_path().string()));
    }
    throw_in_file(session_dir,
                  fs::exists(dir, ec)
                      ? "a file, not a directory: expected a session "
                        "directory holding session.yaml"
                      : "session directory not found");
  }
  const std::string file = (dir / "session.yaml").string();
  if (!fs::is_regular_file(file, ec)) {
    throw_in_file(file, "missing: a session directory needs a session.yaml");
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::ParserException& e) {
    throw_at_line(file, e.mark.line + 1, yaml_syntax_message(e));
  } catch (const YAML::BadFile&) {
    throw_in_file(file, "cannot open file");
  } catch (const YAML::Exception& e) {
    throw_in_file(file, fmt::format("cannot read YAML: {}", e.msg));
  }
  if (!root || root.IsNull()) {
    throw_in_file(file,
                  "empty file: expected the session manifest "
                  "(pushlab_session: 1, ...)");
  }
  ManifestParser parser(file);
  // The directory name, also for "dir/" and "." spellings.
  std::string dir_name =
      fs::weakly_canonical(fs::absolute(dir), ec).filename().string();
  if (dir_name.empty()) dir_name = dir.filename().string();
  try {
    return parse_manifest(root, parser, dir_name);
  } catch (const YAML::Exception& e) {
    throw_in_file(file, fmt::format("cannot read YAML: {}", e.msg));
  }
}

}  // namespace pushlab
