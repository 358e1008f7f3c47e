#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <tbb/global_control.h>

#include <memory>

#include "command.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/output_dir.h"
#include "pushlab/io/provenance.h"
#include "pushlab/io/session_manifest.h"
#include "pushlab/synth/session_generator.h"
#include "usage_error.h"

namespace pushlab {
namespace {

struct SynthArgs {
  SynthOptions synth;
  std::string out;
  std::string resolution = "640x480";
  std::string timestamps = "regular";
  bool table_only = false;
  bool no_distractor = false;
  std::string background = "textured";
  std::string bundle_cover;
  CommonOptions common;
};

void parse_resolution(const std::string& text, SynthOptions& o) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 ||
      (x != 'x' && x != 'X')) {
    throw UsageError(fmt::format("--resolution: expected WxH, got '{}'", text));
  }
  o.width = w;
  o.height = h;
}

int run_synth(SynthArgs& a) {
  parse_resolution(a.resolution, a.synth);
  a.synth.irregular_timestamps = a.timestamps == "irregular";
  a.synth.distractor = !a.no_distractor;
  a.synth.plain_background = a.background == "plain";
  a.synth.progress = !a.common.quiet;
  if (!a.bundle_cover.empty()) {
    double t0 = 0, t1 = 0;
    char comma = 0, extra = 0;
    if (std::sscanf(a.bundle_cover.c_str(), "%lf%c%lf%c", &t0, &comma, &t1,
                    &extra) != 3 ||
        comma != ',') {
      throw UsageError(fmt::format(
          "--bundle-cover: expected START,END (s), got '{}'", a.bundle_cover));
    }
    a.synth.bundle_cover_s = std::array<double, 2>{t0, t1};
  }
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                              resolved_jobs(a.common));
  Provenance provenance("synth", command_line());
  const SynthOptions& o = a.synth;
  provenance.set_option("experiment", o.experiment);
  provenance.set_option("manipulation", o.manipulation);
  provenance.set_option("seed", o.seed);
  provenance.set_option("resolution", fmt::format("{}x{}", o.width, o.height));
  provenance.set_option("fps", o.fps);
  provenance.set_option("noise", o.noise);
  provenance.set_option("occlusion", o.occlusion);
  provenance.set_option("variation", o.variation);
  provenance.set_option("duration_scale", o.duration_scale);
  provenance.set_option("table_only", a.table_only);
  provenance.set_option("video", o.video);
  provenance.set_option("timestamps", a.timestamps);
  provenance.set_option("distortion", o.distortion);
  provenance.set_option("camera_form", o.camera_form);
  provenance.set_option("biotac_form", o.biotac_form);
  provenance.set_option("clock_offset_s", o.clock_offset_s);
  provenance.set_option("format", o.format);
  provenance.set_option("start_time_s", synth_start_time(o));
  if (o.format == "bag") {
    provenance.set_option("bag_image", o.bag_image);
    provenance.set_option("bag_compression", o.bag_compression);
    provenance.set_option("biotac_layout", o.biotac_layout);
    provenance.set_option("bag_pushes", o.bag_pushes);
  }
  provenance.set_option("tag_id", o.tag_id);
  if (o.bundle > 1) provenance.set_option("bundle", o.bundle);
  if (o.bundle_cover_s) {
    provenance.set_option(
        "bundle_cover_s",
        fmt::format("{},{}", (*o.bundle_cover_s)[0], (*o.bundle_cover_s)[1]));
  }
  provenance.set_option("distractor", o.distractor);
  provenance.set_option("background", a.background);
  if (o.line_delay_s > 0) provenance.set_option("line_delay_s", o.line_delay_s);
  provenance.set_option("pushes", o.max_pushes);
  provenance.set_option(
      "group", o.group ? nlohmann::json(*o.group) : nlohmann::json(nullptr));

  check_synth_options(o);
  if (a.table_only && o.format == "bag") {
    throw UsageError(
        "--table-only writes pushes.csv only: not with --format bag");
  }
  OutputDir out(a.out);
  try {
    if (a.table_only) {
      generate_table(o, out);
    } else {
      generate_session(o, out);
    }
  } catch (const OutputError& e) {
    throw OutputError(out.as_final(e.what()));
  }
  out.write_text("provenance.json", provenance.dump());
  out.commit();
  if (!a.common.quiet) {
    spdlog::info("wrote {} session to {}", o.experiment, a.out);
  }
  return 0;
}

}  // namespace

std::function<int()> setup_synth_command(CLI::App& sub) {
  auto a = std::make_shared<SynthArgs>();
  sub.add_option("experiment", a->synth.experiment,
                 "Experiment type of docs/session-format.md")
      ->required()
      ->check(CLI::IsMember(experiment_types()));
  sub.add_option("-o,--out", a->out, "Session directory to write")->required();
  sub.add_option("--seed", a->synth.seed, "Random seed")->capture_default_str();
  sub.add_option("--manipulation", a->synth.manipulation,
                 "yaw or pitch (default: the experiment's, as in the thesis)")
      ->check(CLI::IsMember({"yaw", "pitch"}));
  sub.add_option("--resolution", a->resolution, "Camera frame size WxH")
      ->capture_default_str();
  sub.add_option("--fps", a->synth.fps, "Video frame rate")
      ->capture_default_str();
  sub.add_option("--noise", a->synth.noise,
                 "Scale of sensor noise (PDC, image); 0 = noise-free")
      ->capture_default_str();
  sub.add_option("--occlusion", a->synth.occlusion,
                 "How often fingers cover the tag (1 = about once per 40 s)")
      ->capture_default_str();
  sub.add_option("--variation", a->synth.variation,
                 "Scale of push-to-push variation of the laws")
      ->capture_default_str();
  sub.add_option("--duration-scale", a->synth.duration_scale,
                 "Scale of each action pair's timing (short test sessions)")
      ->capture_default_str();
  sub.add_flag("--table-only", a->table_only,
               "Write only pushes.csv in the extract output format");
  sub.add_option("--video", a->synth.video, "mp4 (H.264), avi (MJPG) or frames")
      ->check(CLI::IsMember({"mp4", "avi", "frames"}))
      ->capture_default_str();
  sub.add_option("--timestamps", a->timestamps,
                 "regular (from fps) or irregular (video_timestamps.csv)")
      ->check(CLI::IsMember({"regular", "irregular"}))
      ->capture_default_str();
  sub.add_option("--distortion", a->synth.distortion,
                 "Lens distortion: auto (by seed), on or off")
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->capture_default_str();
  sub.add_option("--camera-form", a->synth.camera_form,
                 "camera.yaml form: opencv or ros")
      ->check(CLI::IsMember({"opencv", "ros"}))
      ->capture_default_str();
  sub.add_option("--biotac-form", a->synth.biotac_form,
                 "biotac.csv form: native or ros (rostopic echo -p)")
      ->check(CLI::IsMember({"native", "ros"}))
      ->capture_default_str();
  sub.add_option("--clock-offset", a->synth.clock_offset_s,
                 "BioTac clock offset to the session clock, s")
      ->capture_default_str();
  sub.add_option("--format", a->synth.format,
                 "files (video, biotac.csv, ...) or bag (session.bag)")
      ->check(CLI::IsMember({"files", "bag"}))
      ->capture_default_str();
  sub.add_option("--start-time", a->synth.start_time_s,
                 "Session time 0 on the written clocks, s (default 0; for a "
                 "bag 1600000000)");
  sub.add_option("--bag-image", a->synth.bag_image,
                 "Bag video: raw (sensor_msgs/Image) or jpeg or png "
                 "(CompressedImage)")
      ->check(CLI::IsMember({"raw", "jpeg", "png"}))
      ->capture_default_str();
  sub.add_option("--bag-compression", a->synth.bag_compression,
                 "Bag chunks: none, bz2 or lz4")
      ->check(CLI::IsMember({"none", "bz2", "lz4"}))
      ->capture_default_str();
  sub.add_option("--biotac-layout", a->synth.biotac_layout,
                 "Bag sr_robot_msgs/Biotac layout: current or no-electrodes")
      ->check(CLI::IsMember({"current", "no-electrodes"}))
      ->capture_default_str();
  sub.add_option("--bag-pushes", a->synth.bag_pushes,
                 "Bag push log: topic (/pushlab/push) or csv (pushes.csv)")
      ->check(CLI::IsMember({"topic", "csv"}))
      ->capture_default_str();
  sub.add_option("--tag-id", a->synth.tag_id, "The object's tag36h11 id")
      ->capture_default_str();
  sub.add_option("--bundle", a->synth.bundle,
                 "The object carries N tags (2-4) in a row, ids --tag-id and "
                 "up, written as tag.bundle (0: one tag)")
      ->capture_default_str();
  sub.add_option("--bundle-cover", a->bundle_cover,
                 "START,END: a finger covers the bundle's first tag from "
                 "START to END s");
  sub.add_option("--pushes", a->synth.max_pushes,
                 "Only the protocol's first N pushes (0: all)")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--group", a->synth.group,
                 "session.yaml group (default: generated-<manipulation> for "
                 "enhanced and virtual-frame, none for the others)");
  sub.add_flag("--no-distractor", a->no_distractor,
               "Leave out the second tag of another id");
  sub.add_option("--background", a->background,
                 "textured (a hand far behind) or plain (one grey: a scene "
                 "that decodes fast, with --noise 0 and --no-distractor)")
      ->check(CLI::IsMember({"textured", "plain"}))
      ->capture_default_str();
  sub.add_option("--line-delay", a->synth.line_delay_s,
                 "a rolling shutter: seconds between the readings of two "
                 "rows (each row drawn where the object is when it is read; "
                 "camera.yaml gets line_delay_s); 0 = a global shutter. "
                 "1/(fps x height) reads the rows over the whole frame period")
      ->capture_default_str();
  add_common_options(sub, a->common);
  return [a] { return run_synth(*a); };
}

}  // namespace pushlab
