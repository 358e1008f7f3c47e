// Writes session.yaml with every key explicit, in the order of
// docs/session-format.md. Numbers use the shortest text that reads back to the
// same double, so writing and reading again gives the same manifest.
// tag.bundle replaces tag.id and tag.size_m when given. video.timestamps,
// spring_finger, group, biotac.time_unit and biotac.columns
// are left out when unset (no value means none).

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "pushlab/io/input_error.h"
#include "pushlab/io/output_dir.h"
#include "pushlab/io/session_manifest.h"

namespace pushlab {
namespace {

std::string number_text(double value) {
  if (value == 0.0) return "0";  // no "-0"
  return fmt::format("{}", value);
}

template <size_t N>
void emit_numbers(YAML::Emitter& out, const std::array<double, N>& values) {
  out << YAML::Flow << YAML::BeginSeq;
  for (double v : values) out << number_text(v);
  out << YAML::EndSeq;
}

// tag.bundle in apriltag_ros's layout keys, one flow mapping per tag.
void emit_bundle(YAML::Emitter& out,
                 const std::vector<SessionManifest::BundleTag>& bundle) {
  out << YAML::Key << "bundle" << YAML::Value << YAML::BeginSeq;
  for (const SessionManifest::BundleTag& tag : bundle) {
    out << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "id" << YAML::Value << tag.id;
    out << YAML::Key << "size" << YAML::Value << number_text(tag.size_m);
    const char* position[] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i) {
      out << YAML::Key << position[i] << YAML::Value
          << number_text(tag.position_m[i]);
    }
    const char* quaternion[] = {"qw", "qx", "qy", "qz"};
    for (int i = 0; i < 4; ++i) {
      out << YAML::Key << quaternion[i] << YAML::Value
          << number_text(tag.quaternion[i]);
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
}

}  // namespace

void write_session_manifest(const std::string& path, const SessionManifest& m) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "pushlab_session" << YAML::Value << m.format_version;
  out << YAML::Key << "name" << YAML::Value << m.name;
  out << YAML::Key << "experiment" << YAML::Value << m.experiment;
  out << YAML::Key << "manipulation" << YAML::Value << m.manipulation;
  out << YAML::Key << "support_model" << YAML::Value << m.support_model;
  out << YAML::Key << "push_finger" << YAML::Value << m.push_finger;
  if (m.spring_finger) {
    out << YAML::Key << "spring_finger" << YAML::Value << *m.spring_finger;
  }
  if (m.group) out << YAML::Key << "group" << YAML::Value << *m.group;
  out << YAML::Key << "expected_axis" << YAML::Value;
  emit_numbers(out, m.expected_axis);
  if (m.bag) {
    out << YAML::Key << "bag" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "file" << YAML::Value << m.bag->file;
    out << YAML::Key << "time" << YAML::Value << m.bag->time;
    out << YAML::EndMap;
  }
  out << YAML::Key << "camera" << YAML::Value;
  if (m.camera_topic) {
    out << YAML::BeginMap << YAML::Key << "topic" << YAML::Value
        << *m.camera_topic << YAML::EndMap;
  } else {
    out << m.camera;
  }

  out << YAML::Key << "video" << YAML::Value << YAML::BeginMap;
  if (m.video.topic) {
    out << YAML::Key << "topic" << YAML::Value << *m.video.topic;
  } else {
    out << YAML::Key << "file" << YAML::Value << m.video.file;
    if (m.video.timestamps) {
      out << YAML::Key << "timestamps" << YAML::Value << *m.video.timestamps;
    }
    out << YAML::Key << "fps" << YAML::Value << number_text(m.video.fps);
    out << YAML::Key << "start_time" << YAML::Value
        << number_text(m.video.start_time);
  }
  out << YAML::EndMap;

  out << YAML::Key << "tag" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "family" << YAML::Value << m.tag.family;
  if (m.tag.bundle.empty()) {
    out << YAML::Key << "id" << YAML::Value << m.tag.id;
    out << YAML::Key << "size_m" << YAML::Value << number_text(m.tag.size_m);
  }
  out << YAML::Key << "object_offset_m" << YAML::Value;
  emit_numbers(out, m.tag.object_offset_m);
  if (!m.tag.bundle.empty()) emit_bundle(out, m.tag.bundle);
  out << YAML::EndMap;

  out << YAML::Key << "biotac" << YAML::Value << YAML::BeginMap;
  if (m.biotac.topic) {
    out << YAML::Key << "topic" << YAML::Value << *m.biotac.topic;
  } else {
    out << YAML::Key << "file" << YAML::Value << m.biotac.file;
  }
  out << YAML::Key << "clock_offset_s" << YAML::Value
      << number_text(m.biotac.clock_offset_s);
  out << YAML::Key << "fingers" << YAML::Value << YAML::Flow
      << m.biotac.fingers;
  if (m.biotac.time_unit) {
    out << YAML::Key << "time_unit" << YAML::Value << *m.biotac.time_unit;
  }
  if (!m.biotac.columns.empty()) {
    out << YAML::Key << "columns" << YAML::Value << YAML::BeginMap;
    for (const auto& [native, column] : m.biotac.columns) {
      out << YAML::Key << native << YAML::Value << column;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndMap;

  out << YAML::Key << "pushes" << YAML::Value;
  if (m.pushes_topic) {
    out << YAML::BeginMap << YAML::Key << "topic" << YAML::Value
        << *m.pushes_topic << YAML::EndMap;
  } else {
    out << m.pushes;
  }

  out << YAML::Key << "timing" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "baseline_s" << YAML::Value;
  emit_numbers(out, m.timing.baseline_s);
  out << YAML::Key << "samples_s" << YAML::Value;
  emit_numbers(out, m.timing.samples_s);
  out << YAML::Key << "window_s" << YAML::Value;
  emit_numbers(out, m.timing.window_s);
  out << YAML::EndMap;

  if (!m.notes_yaml.empty()) {
    YAML::Node notes;
    try {
      notes = YAML::Load(m.notes_yaml);
    } catch (const YAML::Exception& e) {
      throw std::invalid_argument(
          fmt::format("session manifest notes are not valid YAML: {}", e.msg));
    }
    out << YAML::Key << "notes" << YAML::Value << notes;
  }
  out << YAML::EndMap;
  if (!out.good()) {
    throw std::runtime_error(
        fmt::format("{}: cannot emit YAML: {}", path, out.GetLastError()));
  }
  write_file_atomic(path, std::string(out.c_str()) + "\n");
}

}  // namespace pushlab
