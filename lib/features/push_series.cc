#include "pushlab/features/push_series.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "pushlab/features/rotation.h"
#include "pushlab/io/biotac_rows.h"
#include "pushlab/stats/angles.h"

namespace pushlab {
namespace {

// Grid index of the first instant at or after t (last_index: at or before);
// a hair of slack keeps t = k / 50 itself on the grid.
long first_index(double t) {
  return static_cast<long>(std::ceil(t * kSeriesRate - 1e-6));
}
long last_index(double t) {
  return static_cast<long>(std::floor(t * kSeriesRate + 1e-6));
}

// R_0: the chordal mean of the tracked frames within span_s of the first.
std::optional<Eigen::Matrix3d> first_rotation(const Track& track,
                                              double span_s) {
  std::vector<Eigen::Matrix3d> rotations;
  double t_first = 0;
  for (const TrackedFrame& f : track.frames) {
    if (!f.detected) continue;
    if (rotations.empty()) t_first = f.t;
    if (f.t > t_first + span_s) break;
    rotations.push_back(f.rotation);
  }
  if (rotations.empty()) return std::nullopt;
  return chordal_mean_rotation(rotations);
}

// The attitude at t against `reference`, missing without one or a pose.
std::optional<Eigen::Vector3d> attitude_at(
    const Track& track, double t,
    const std::optional<Eigen::Matrix3d>& reference,
    const SeriesOptions& options) {
  if (!reference) return std::nullopt;
  const std::optional<Eigen::Matrix3d> r =
      rotation_at(track, t, options.max_frame_gap_s);
  if (!r) return std::nullopt;
  return tait_bryan_zyx_angles(reference->transpose() * *r) * kDegPerRad;
}

// One grid row at `t` (session clock): each finger's PDC minus its offset
// (the push's baseline, or 0 for raw signals), the attitude against
// `reference`. `t_row` is what the row's time column says.
SeriesRow grid_row(double t, double t_row,
                   const std::vector<FingerSignal>& fingers,
                   const std::vector<std::optional<double>>& offsets,
                   const Track& track,
                   const std::optional<Eigen::Matrix3d>& reference,
                   const SeriesOptions& options) {
  SeriesRow row;
  row.t = t_row;
  for (size_t f = 0; f < fingers.size(); ++f) {
    const std::optional<double> raw =
        pdc_at(fingers[f].signal, t, options.features.haptic);
    row.pdc.push_back(raw && offsets[f]
                          ? std::optional<double>(*raw - *offsets[f])
                          : std::nullopt);
  }
  row.attitude_deg = attitude_at(track, t, reference, options);
  return row;
}

}  // namespace

std::optional<Eigen::Matrix3d> rotation_at(const Track& track, double t,
                                           double max_gap_s) {
  const auto& frames = track.frames;
  // The first frame at or after t, then the nearest tracked ones around t,
  // looking no farther than max_gap_s.
  const size_t at = std::lower_bound(frames.begin(), frames.end(), t,
                                     [](const TrackedFrame& f, double v) {
                                       return f.t < v;
                                     }) -
                    frames.begin();
  const TrackedFrame* after = nullptr;
  for (size_t i = at; i < frames.size() && frames[i].t - t <= max_gap_s; ++i) {
    if (frames[i].detected) {
      after = &frames[i];
      break;
    }
  }
  if (!after) return std::nullopt;
  if (after->t == t) return after->rotation;
  const TrackedFrame* before = nullptr;
  for (size_t i = at; i > 0 && t - frames[i - 1].t <= max_gap_s; --i) {
    if (frames[i - 1].detected) {
      before = &frames[i - 1];
      break;
    }
  }
  if (!before) return std::nullopt;
  const double w = (t - before->t) / (after->t - before->t);
  const Eigen::Vector3d step =
      rotation_vector(before->rotation.transpose() * after->rotation);
  return before->rotation * rotation_matrix(w * step);
}

SessionSeries compute_session_series(const SessionManifest& manifest,
                                     const BiotacLog& biotac,
                                     const Track& track,
                                     const SessionFeatures& features,
                                     const SeriesOptions& options) {
  SessionSeries out;
  const std::vector<FingerSignal> fingers = finger_signals(manifest, biotac);
  for (const FingerSignal& f : fingers) out.fingers.push_back(f.finger);
  const auto& timing = manifest.timing;

  const long k_from =
      std::lround(kSeriesRate * (timing.baseline_s[0] - options.lead_s));
  const long k_to =
      std::lround(kSeriesRate * (timing.window_s[1] + options.tail_s));
  for (const PushFeatures& push : features.pushes) {
    const double t0 = push.push.t_start;
    std::vector<std::optional<double>> baselines;
    for (const FingerSignal& f : fingers) {
      const FingerFeatures* ff = find_finger(push, f.finger);
      baselines.push_back(ff ? ff->baseline : std::nullopt);
    }
    const std::optional<ReferencePose> ref =
        reference_pose(track, t0, timing, options.features.reference_lead_s);
    const std::optional<Eigen::Matrix3d> r_ref =
        ref ? std::optional<Eigen::Matrix3d>(ref->rotation) : std::nullopt;
    PushSeries series;
    series.push_id = push.push.push_id;
    for (long k = k_from; k <= k_to; ++k) {
      const double t_rel = static_cast<double>(k) / kSeriesRate;
      series.rows.push_back(grid_row(t0 + t_rel, t_rel, fingers, baselines,
                                     track, r_ref, options));
    }
    out.pushes.push_back(std::move(series));
  }

  if (!options.signals) return out;
  if (static_cast<long long>(biotac.t.size()) != biotac.rows()) {
    throw std::logic_error(
        "compute_session_series: signals need every row of the BioTac log; "
        "stream them (SignalRows) from a log read around the pushes");
  }
  SignalRows signals(
      manifest, biotac.whole(), track, options,
      [&out](const SeriesRow& row) { out.signals.push_back(row); });
  replay_rows(biotac, manifest.biotac.clock_offset_s, {&signals.sink()});
  return out;
}

SignalRows::SignalRows(const SessionManifest& manifest,
                       const BiotacTimeline& biotac_times, const Track& track,
                       const SeriesOptions& options, Emit emit)
    : track_(track),
      options_(options),
      r_0_(first_rotation(track, options.first_frames_s)),
      emit_(std::move(emit)) {
  // The whole session: from the first to the last instant either stream has.
  double t_first = biotac_times.first() + manifest.biotac.clock_offset_s;
  double t_last = biotac_times.last() + manifest.biotac.clock_offset_s;
  if (!track.frames.empty()) {
    t_first = std::min(t_first, track.frames.front().t);
    t_last = std::max(t_last, track.frames.back().t);
  }
  sampler_.emplace(
      first_index(t_first), last_index(t_last), kSeriesRate,
      options.features.haptic,
      [this](long k, const std::vector<std::optional<double>>& pdc) {
        const double t = static_cast<double>(k) / kSeriesRate;
        row_.t = t;
        row_.pdc = pdc;
        row_.attitude_deg = attitude_at(track_, t, r_0_, options_);
        emit_(row_);
      });
}

}  // namespace pushlab
