#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pushlab/io/output_dir.h"
#include "pushlab/io/session_manifest.h"
#include "pushlab/synth/protocol.h"

namespace pushlab {

// Options of `pushlab synth` (docs/cli.md) plus the forms a real lab may record
// in, so that every reader path can be exercised by generated sessions.
struct SynthOptions {
  std::string experiment;
  std::string manipulation;  // empty: the experiment's default
  uint64_t seed = 1;
  int width = 640;
  int height = 480;
  double fps = 30;
  double noise = 1;                 // scales sensor noise (PDC and image)
  double occlusion = 1;             // scales how often fingers cover the tag
  double variation = 1;             // scales push-to-push variation of the laws
  double duration_scale = 1;        // scales each action pair's timing
  std::string distortion = "auto";  // auto (by seed) | on | off
  std::string video = "mp4";        // mp4 (H.264) | avi (MJPG) | frames
  bool irregular_timestamps = false;   // writes video_timestamps.csv
  std::string camera_form = "opencv";  // opencv | ros
  std::string biotac_form = "native";  // native | ros
  double clock_offset_s = 0.0;
  // files (session.yaml, camera.yaml, video, biotac.csv, pushes.csv) or bag
  // (session.yaml and session.bag; docs/session-format.md).
  std::string format = "files";
  // Session time 0 on every clock written; unset: 0 for files, 1.6e9 s for a
  // bag (ROS time 0 is not a valid stamp).
  std::optional<double> start_time_s;
  std::string bag_image = "raw";          // raw (Image) | jpeg | png
  std::string bag_compression = "lz4";    // none | bz2 | lz4
  std::string biotac_layout = "current";  // current | no-electrodes
  std::string bag_pushes = "topic";       // topic | csv
  int tag_id = 7;
  double tag_size_m = 0.040;
  // > 1: the object's bottom face carries this many tags in a row (ids
  // tag_id, tag_id + 1, ...), written as tag.bundle (synth_bundle_layout).
  int bundle = 0;
  // A finger over the bundle's first tag from [0] to [1] s (session clock).
  std::optional<std::array<double, 2>> bundle_cover_s;
  bool distractor = true;
  // An untextured background: the simpler scene of scripts/bench-extract,
  // which decodes faster and shows what tracking costs beside decoding.
  bool plain_background = false;
  // > 0: a rolling shutter, rows read this many seconds apart (the row
  // through the principal point at the frame's time); camera.yaml gets it
  // as line_delay_s.
  double line_delay_s = 0;
  int max_pushes = 0;  // > 0: only the protocol's first N pushes
  // session.yaml group; unset: generated-<manipulation> for the compared
  // experiments (enhanced, virtual-frame), none for the others.
  std::optional<std::string> group;
  bool progress = true;
};

// Throws SettingError naming the field for values out of range.
void check_synth_options(const SynthOptions& options);

// The tags of options.bundle in a row along the face's long side, centred
// on the face (the bundle frame is the single tag's frame): edge
// min(tag_size_m, what fits), 5 mm apart. The first is printed on the face,
// the others are stickers 0.1 mm proud of it (z = -0.1 mm). Empty for no
// bundle.
std::vector<SessionManifest::BundleTag> synth_bundle_layout(
    const SynthOptions& options);

// Where session time 0 is on the written clocks (start_time_s or its default).
double synth_start_time(const SynthOptions& options);

// The experiment's protocol for these options (validated, cut to --pushes).
Protocol synth_protocol(const SynthOptions& options);

// Writes a generated session (session.yaml, camera.yaml, video, biotac.csv,
// pushes.csv, truth/; or session.yaml, session.bag, truth/) into `out`.
// Throws SettingError for bad options.
void generate_session(const SynthOptions& options, OutputDir& out);

// --table-only: a pushes.csv in the extract output format, features drawn
// from the same laws and variation, without signals or video.
void generate_table(const SynthOptions& options, OutputDir& out);

}  // namespace pushlab
