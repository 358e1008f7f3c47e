// pushlab extract SESSION -o OUT: re-tracks the tag, computes the per-push
// features of docs/methods.md section 1 and writes track.csv, pushes.csv,
// fingers.csv, series.csv, signals.csv, the figures and provenance.json
// (docs/cli.md).

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>

#include "command.h"
#include "extract.h"
#include "extract_plots.h"
#include "pushlab/features/finger_tables.h"
#include "pushlab/features/pdc_envelope.h"
#include "pushlab/features/push_features.h"
#include "pushlab/features/push_series.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/output_dir.h"
#include "pushlab/io/progress.h"
#include "pushlab/io/provenance.h"
#include "pushlab/io/session.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

struct ExtractArgs {
  std::string session;
  std::string out;
  bool plots = false;
  double slip_pk4 = -1;  // < 0: 3 x the session's median |pk4|
  CommonOptions common;
};

}  // namespace

std::vector<std::string> session_inputs(const Session& s) {
  const fs::path dir(s.dir);
  const SessionManifest& m = s.manifest;
  // A bag is one input, however many streams it holds.
  std::vector<std::string> files{(dir / "session.yaml").string()};
  if (m.bag) files.push_back((dir / m.bag->file).string());
  if (!m.camera_topic) files.push_back((dir / m.camera).string());
  if (m.video.topic) {
    // in the bag
  } else if (s.video.image_dir) {
    std::vector<std::string> images;
    for (const auto& e : fs::directory_iterator(s.video.path)) {
      if (e.is_regular_file()) images.push_back(e.path().string());
    }
    std::sort(images.begin(), images.end());
    files.insert(files.end(), images.begin(), images.end());
  } else {
    files.push_back(s.video.path.empty() ? (dir / m.video.file).string()
                                         : s.video.path);
  }
  if (m.video.timestamps) files.push_back((dir / *m.video.timestamps).string());
  if (!m.biotac.topic) files.push_back(s.biotac.file);
  if (!m.pushes_topic) files.push_back(s.pushes.file);
  return files;
}

std::pair<double, double> kept_biotac_margins(const SeriesOptions& series) {
  const HapticOptions& h = series.features.haptic;
  const double reach = h.average_half_width_s + h.max_gap_s;
  return {std::max(series.lead_s, 0.2) + reach,
          std::max(series.tail_s, 1.2) + reach};
}

Extraction extract_session(const std::string& session_dir,
                           const CommonOptions& common,
                           const FeatureOptions& options,
                           TrackOptions& track_options) {
  Extraction e;
  SessionOpenOptions open;
  open.scan_video = false;  // the tracker reads every frame anyway
  SeriesOptions series;
  series.features = options;
  open.biotac_margins_s = kept_biotac_margins(series);
  e.session = open_session(session_dir, open);
  for (const std::string& w : e.session.warnings) spdlog::warn("{}", w);
  track_options.jobs = resolved_jobs(common);
  Progress progress("tracking", e.session.video.frames, !common.quiet);
  e.track = track_video(e.session, track_options, [&progress](long done, long) {
    progress.update(done);
  });
  progress.finish();
  for (const std::string& w : e.track.warnings) spdlog::warn("{}", w);
  if (e.track.frames_read > 0) {
    const double per_frame = 1e3 / static_cast<double>(e.track.frames_read);
    spdlog::debug(
        "tracking CPU per frame over {} frames: decode {:.3f} ms, detection "
        "{:.3f} ms, refinement {:.3f} ms",
        e.track.frames_read, e.track.cpu_decode_s * per_frame,
        e.track.cpu_detection_s * per_frame,
        e.track.cpu_refinement_s * per_frame);
    spdlog::debug(
        "photometric refinements: {} run, {} discarded for leaving their "
        "start's neighbourhood ({} of them stopped after the first round)",
        e.track.refinements, e.track.refinements_left_start,
        e.track.refinements_stopped);
    if (e.session.camera.line_delay_s != 0) {
      spdlog::debug(
          "rolling shutter (line delay {} s): {} refined frames moved to the "
          "time the principal row is read",
          e.session.camera.line_delay_s, e.track.rolling_shutter_frames);
    }
  }
  e.features = compute_session_features(e.session, e.track, options);
  return e;
}

namespace {

// signals.csv, one row at a time as the BioTac log streams past once more:
// its grid covers the whole session at 50 Hz, too long a table to build in
// memory for a long log.
void write_signals(OutputDir& out, const Session& session, const Track& track,
                   const SessionSeries& series, const SeriesOptions& options,
                   PdcEnvelope& envelope) {
  out.write_pieces("signals.csv", [&](const OutputDir::Put& put) {
    CsvWriter csv(signals_table_header(series.fingers));
    SignalRows rows(session.manifest, session.biotac.whole(), track, options,
                    [&](const SeriesRow& row) {
                      csv.cell(row.t);
                      signal_cells(csv, row);
                      if (csv.text().size() > (1 << 20)) put(csv.take_text());
                    });
    stream_biotac(session, {&rows.sink(), &envelope});
    put(csv.take_text());
  });
}

// The error inter-frame coding adds to every pose's sd (coding_error.h):
// zero for intra-only video, null where it could not be measured.
nlohmann::json video_coding_json(const Track& track) {
  const auto& sd = track.coding_sd;
  nlohmann::json j;
  j["intra_frames_measured"] = track.coding_intra_frames;
  if (!sd.allFinite()) {
    j["sd_rotation_deg"] = nullptr;
    j["sd_position_mm"] = nullptr;
    return j;
  }
  const Eigen::Vector3d r = sd.head<3>() * (180 / M_PI);
  const Eigen::Vector3d p = sd.tail<3>() * 1000;
  j["sd_rotation_deg"] = {r[0], r[1], r[2]};
  j["sd_position_mm"] = {p[0], p[1], p[2]};
  return j;
}

// One warning counting why pushes lack features (pushes.csv's reason), so
// that a run with every feature empty says why.
void warn_missing_features(const SessionFeatures& features) {
  std::map<std::string, long> counts;
  long lacking = 0;
  for (const PushFeatures& p : features.pushes) {
    if (p.reason.empty()) continue;
    ++lacking;
    size_t from = 0;
    while (from <= p.reason.size()) {
      const size_t to = std::min(p.reason.find("; ", from), p.reason.size());
      std::string part = p.reason.substr(from, to - from);
      // The fraction differs push by push: counted as one reason.
      const size_t tracked = part.find("tag tracked in ");
      if (tracked != std::string::npos) {
        part = part.substr(0, tracked) + "tag tracked in too few frames";
      }
      ++counts[part];
      from = to + 2;
    }
  }
  if (lacking == 0) return;
  std::vector<std::string> parts;
  for (const auto& [reason, n] : counts) {
    parts.push_back(fmt::format("{} x {}", n, reason));
  }
  spdlog::warn(
      "{} of {} pushes lack features ({}): the reason column of "
      "pushes.csv says which and why",
      lacking, features.pushes.size(), fmt::join(parts, ", "));
}

int run_extract(const ExtractArgs& a) {
  Provenance provenance("extract", command_line());
  FeatureOptions options;
  if (a.slip_pk4 >= 0) options.slip_pk4 = a.slip_pk4;
  TrackOptions track_options;
  const Extraction e =
      extract_session(a.session, a.common, options, track_options);
  const Session& session = e.session;
  const Track& track = e.track;
  const SessionFeatures& features = e.features;
  warn_missing_features(features);

  for (const std::string& f : session_inputs(session)) provenance.add_input(f);
  provenance.set_option("session",
                        fs::absolute(a.session).lexically_normal().string());
  provenance.set_option("plots", a.plots);
  provenance.set_option("slip_pk4", features.slip_pk4
                                        ? nlohmann::json(*features.slip_pk4)
                                        : nlohmann::json(nullptr));
  provenance.set_option("slip_pk4_rule",
                        a.slip_pk4 >= 0 ? "given" : "3 x median |pk4|");
  provenance.set_option("track_refine", track_options.refine);
  provenance.set_option("track_smooth", track_options.smooth);
  provenance.set_option("track_min_margin", track_options.min_margin);

  SeriesOptions series_options;
  series_options.features = options;
  series_options.signals = false;  // streamed below, row by row
  const SessionSeries series = compute_session_series(
      session.manifest, session.biotac, track, features, series_options);

  OutputDir out(a.out);
  out.write_text("track.csv", track_table_csv(track));
  out.write_text("pushes.csv", push_table_csv(features));
  out.write_text("fingers.csv", finger_table_csv(features));
  out.write_pieces("series.csv", [&series](const OutputDir::Put& put) {
    series_table_pieces(series, put);
  });
  // signals.png's PDC, gathered while signals.csv is written.
  PdcEnvelope envelope(std::make_pair(session.t_begin, session.t_end));
  write_signals(out, session, track, series, series_options, envelope);
  try {  // the figures' writers are given staging paths
    plot_session_signals(out.path("signals.png").string(), session, envelope,
                         track, features);
    if (a.plots) {
      for (const PushFeatures& p : features.pushes) {
        plot_push(
            out.path(fmt::format("pushes/{}.png", p.push.push_id)).string(),
            session, track, p);
      }
    }
  } catch (const OutputError& e) {
    throw OutputError(out.as_final(e.what()));
  }
  provenance.set_extra("frames", track.frames_read);
  provenance.set_extra("frames_lost", track.frames_lost);
  provenance.set_extra("video_coding", video_coding_json(track));
  out.write_text("provenance.json", provenance.dump());
  out.commit();

  long detected = 0, haptic = 0, visual = 0;
  for (const TrackedFrame& f : track.frames) detected += f.detected;
  for (const PushFeatures& p : features.pushes) {
    haptic += p.haptic.haptic_ok;
    visual += p.visual.visual_ok;
  }
  if (a.common.quiet) return 0;
  spdlog::info(
      "{}: {} frames ({} with the tag), {} pushes ({} haptic_ok, {} "
      "visual_ok) -> {}",
      session.manifest.name, track.frames.size(), detected,
      features.pushes.size(), haptic, visual, a.out);
  return 0;
}

}  // namespace

std::function<int()> setup_extract_command(CLI::App& sub) {
  auto a = std::make_shared<ExtractArgs>();
  sub.add_option("session", a->session, "Session directory")->required();
  sub.add_option("-o,--out", a->out, "Output directory")->required();
  sub.add_flag("--plots", a->plots, "Also write pushes/<push_id>.png");
  sub.add_option("--slip-pk4", a->slip_pk4,
                 "pk4 above which a push is a slip, counts (default: 3 x "
                 "the session's median |pk4|)")
      ->check(CLI::NonNegativeNumber);
  add_common_options(sub, a->common);
  return [a] { return run_extract(*a); };
}

}  // namespace pushlab
