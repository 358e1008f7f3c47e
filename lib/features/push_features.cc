#include "pushlab/features/push_features.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pushlab/features/missing_reason.h"
#include "pushlab/features/pose_uncertainty.h"
#include "pushlab/features/rotation.h"
#include "pushlab/io/csv_writer.h"
#include "pushlab/io/push_table.h"
#include "pushlab/stats/angles.h"

namespace pushlab {
namespace {

double median(std::vector<double> values) {
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  if (values.size() % 2 == 1) return values[mid];
  const double upper = values[mid];
  return 0.5 *
         (upper + *std::max_element(values.begin(), values.begin() + mid));
}

// Median spacing of the frames: the frame interval the video runs at.
double frame_interval(const Track& track) {
  std::vector<double> dt;
  for (size_t i = 1; i < track.frames.size(); ++i) {
    dt.push_back(track.frames[i].t - track.frames[i - 1].t);
  }
  return dt.empty() ? 0.0 : median(dt);
}

// Frames with t in [from, to], as an index range.
std::pair<size_t, size_t> frames_between(const Track& track, double from,
                                         double to) {
  const auto& f = track.frames;
  const auto lo =
      std::lower_bound(f.begin(), f.end(), from,
                       [](const TrackedFrame& a, double t) { return a.t < t; });
  const auto hi =
      std::upper_bound(f.begin(), f.end(), to,
                       [](double t, const TrackedFrame& a) { return t < a.t; });
  return {static_cast<size_t>(lo - f.begin()),
          static_cast<size_t>(std::max(lo, hi) - f.begin())};
}

// The sd of V_r, rot_deg, delta_deg (the frame at t*) and trans_mm (the
// frame of the largest displacement) against the reference's frames.
void set_feature_sd(VisualFeatures& v, const Track& track,
                    const ReferencePose& ref, size_t i_star, size_t i_trans,
                    const Eigen::Vector3d& expected_axis) {
  FrameCombination mean;
  for (size_t i : ref.frames) {
    mean.frames.push_back(&track.frames[i]);
    mean.weights.push_back(1.0 / static_cast<double>(ref.frames.size()));
  }
  const Eigen::Vector3d& vr = *v.rotation_vector;
  const Eigen::Matrix3d cov =
      rotation_vector_covariance(vr, mean, track.frames[i_star]);
  v.rotation_vector_sd = cov.diagonal().cwiseMax(0).cwiseSqrt();
  v.delta_sd_deg =
      std::sqrt(std::max(0.0, expected_axis.dot(cov * expected_axis))) *
      kDegPerRad;
  // |V_r| to first order: its sd along V_r (biased when |V_r| ~ sd).
  if (vr.norm() > 0) {
    const Eigen::Vector3d u = vr.normalized();
    v.rot_sd_deg = std::sqrt(std::max(0.0, u.dot(cov * u))) * kDegPerRad;
  }
  const TrackedFrame& moved = track.frames[i_trans];
  const Eigen::Vector3d d = moved.position_m - ref.position_m;
  bool known = (moved.position_sd_m.array() > 0).all();
  for (const TrackedFrame* f : mean.frames) {
    known = known && (f->position_sd_m.array() > 0).all();
  }
  if (!known || !(d.norm() > 0)) return;
  const FrameCombination single{{&moved}, {1.0}};
  const Eigen::Vector3d var = position_error_covariance(single, single) +
                              position_error_covariance(mean, mean) -
                              2 * position_error_covariance(single, mean);
  const Eigen::Vector3d u = d.normalized();
  v.trans_sd_mm = std::sqrt(std::max(0.0, u.cwiseProduct(u).dot(var))) * 1000.0;
}

}  // namespace

std::optional<ReferencePose> reference_pose(
    const Track& track, double t0, const SessionManifest::Timing& timing,
    double lead_s) {
  // Rotation average of the tracked frames just before t0.
  std::vector<Eigen::Matrix3d> rotations;
  std::vector<size_t> frames;
  Eigen::Vector3d p_sum = Eigen::Vector3d::Zero();
  const auto [rlo, rhi] = frames_between(track, t0 - lead_s, t0);
  for (size_t i = rlo; i < rhi; ++i) {
    if (!track.frames[i].detected) continue;
    rotations.push_back(track.frames[i].rotation);
    p_sum += track.frames[i].position_m;
    frames.push_back(i);
  }
  if (rotations.empty()) {
    const auto [lo, hi] =
        frames_between(track, t0 + timing.window_s[0], t0 + timing.window_s[1]);
    for (size_t i = lo; i < hi; ++i) {
      if (!track.frames[i].detected) continue;
      rotations.push_back(track.frames[i].rotation);
      p_sum = track.frames[i].position_m;
      frames.push_back(i);
      break;
    }
  }
  if (rotations.empty()) return std::nullopt;
  ReferencePose ref;
  ref.rotation = chordal_mean_rotation(rotations);
  ref.position_m = p_sum / static_cast<double>(rotations.size());
  ref.frames = std::move(frames);
  return ref;
}

VisualFeatures compute_visual_features(const Track& track, double t0,
                                       const SessionManifest::Timing& timing,
                                       const Eigen::Vector3d& expected_axis,
                                       const FeatureOptions& options,
                                       std::optional<double> t_return_limit) {
  VisualFeatures v;
  if (track.frames.empty()) return v;
  const double w0 = t0 + timing.window_s[0];
  const double w1 = t0 + timing.window_s[1];
  const double dt = frame_interval(track);

  // Frames the window would hold: those present plus, where the window runs
  // past either end of the video, the frame slots missing there.
  const auto [lo, hi] = frames_between(track, w0, w1);
  long tracked = 0;
  for (size_t i = lo; i < hi; ++i) tracked += track.frames[i].detected;
  const double uncovered = std::max(0.0, track.frames.front().t - w0) +
                           std::max(0.0, w1 - track.frames.back().t);
  const long outside = dt > 0 ? static_cast<long>(uncovered / dt) : 0;
  const long expected = static_cast<long>(hi - lo) + outside;
  if (expected > 0) v.tracked_frac = static_cast<double>(tracked) / expected;
  const bool covered = outside == 0 && hi > lo;
  if (!covered || !v.tracked_frac ||
      *v.tracked_frac < options.min_tracked_frac) {
    return v;
  }

  const std::optional<ReferencePose> ref =
      reference_pose(track, t0, timing, options.reference_lead_s);
  if (!ref) return v;
  v.r_ref = ref->rotation;
  v.p_ref = ref->position_m;

  // Precision weights from the window's typical per-axis sd.
  Eigen::Vector3d weight = Eigen::Vector3d::Ones();
  {
    std::vector<double> sd[3];
    for (size_t i = lo; i < hi; ++i) {
      if (!track.frames[i].detected) continue;
      for (int k = 0; k < 3; ++k) {
        sd[k].push_back(track.frames[i].rotation_sd_rad[k]);
      }
    }
    Eigen::Vector3d s;
    for (int k = 0; k < 3; ++k) s[k] = median(sd[k]);
    if ((s.array() > 0).all() && s.allFinite()) {
      weight = Eigen::Vector3d::Constant(s.minCoeff()).cwiseQuotient(s);
    }
  }

  double best_score = -1;
  double trans = -1;
  size_t i_star = lo, i_trans = lo;
  Eigen::Matrix3d best_r = Eigen::Matrix3d::Identity();
  Eigen::Vector3d best_v = Eigen::Vector3d::Zero();
  for (size_t i = lo; i < hi; ++i) {
    const TrackedFrame& f = track.frames[i];
    if (!f.detected) continue;
    const Eigen::Matrix3d r = v.r_ref.transpose() * f.rotation;
    const Eigen::Vector3d rv = rotation_vector(r);
    // First maximum wins on ties, so the choice is deterministic.
    const double score = rv.cwiseProduct(weight).squaredNorm();
    if (score > best_score) {
      best_score = score;
      best_r = r;
      best_v = rv;
      v.t_star = f.t;
      i_star = i;
    }
    const double moved = (f.position_m - v.p_ref).norm() * 1000.0;
    if (moved > trans) trans = moved, i_trans = i;
  }
  v.visual_ok = true;
  v.rotation_vector = best_v;
  v.rot_deg = best_v.norm() * kDegPerRad;
  v.delta_deg = best_v.dot(expected_axis) * kDegPerRad;
  const Eigen::Vector3d tb = tait_bryan_zyx_angles(best_r);
  v.yaw_deg = tb[0] * kDegPerRad;
  v.pitch_deg = tb[1] * kDegPerRad;
  v.roll_deg = tb[2] * kDegPerRad;
  v.trans_mm = trans;
  set_feature_sd(v, track, *ref, i_star, i_trans, expected_axis);

  // Has the object come back? The last tracked pose up to the return instant.
  double t_return = w1 + options.return_delay_s;
  if (t_return_limit) t_return = std::min(t_return, *t_return_limit);
  if (t_return > w1 && track.frames.back().t >= t_return - std::max(dt, 0.0)) {
    const auto [blo, bhi] = frames_between(track, w1, t_return);
    for (size_t i = bhi; i > blo; --i) {
      const TrackedFrame& f = track.frames[i - 1];
      if (!f.detected) continue;
      v.return_deg =
          rotation_vector(v.r_ref.transpose() * f.rotation).norm() * kDegPerRad;
      break;
    }
  }
  return v;
}

SessionFeatures compute_session_features(const SessionManifest& manifest,
                                         const BiotacLog& biotac,
                                         const PushLog& pushes,
                                         const Track& track,
                                         const FeatureOptions& options) {
  SessionFeatures out;
  out.session = manifest.name;
  out.carried_columns = pushes.carried_columns;
  out.spring_finger = manifest.spring_finger;
  const PdcSignal signal =
      pdc_signal(biotac, manifest.push_finger, manifest.biotac.clock_offset_s);
  const std::vector<FingerSignal> fingers = finger_signals(manifest, biotac);
  const Eigen::Vector3d axis(manifest.expected_axis[0],
                             manifest.expected_axis[1],
                             manifest.expected_axis[2]);
  std::vector<double> starts;
  for (const PushCommand& p : pushes.pushes) starts.push_back(p.t_start);
  std::sort(starts.begin(), starts.end());

  std::vector<double> abs_pk4;
  for (const PushCommand& p : pushes.pushes) {
    PushFeatures f;
    f.push = p;
    f.haptic = compute_haptic_features(signal, p.t_start, manifest.timing,
                                       options.haptic);
    for (const FingerSignal& finger : fingers) {
      f.fingers.push_back(compute_finger_features(
          finger, p.t_start, manifest.timing, options.haptic));
    }
    const auto next = std::upper_bound(starts.begin(), starts.end(), p.t_start);
    const std::optional<double> limit =
        next != starts.end() ? std::optional<double>(*next) : std::nullopt;
    f.visual = compute_visual_features(track, p.t_start, manifest.timing, axis,
                                       options, limit);
    f.reason = missing_reason(f, signal, track, manifest.timing, options);
    if (f.haptic.pk4) abs_pk4.push_back(std::fabs(*f.haptic.pk4));
    out.pushes.push_back(std::move(f));
  }

  out.slip_pk4 = options.slip_pk4;
  if (!out.slip_pk4 && !abs_pk4.empty()) {
    out.slip_pk4 = options.slip_pk4_factor * median(abs_pk4);
  }
  for (PushFeatures& f : out.pushes) {
    const std::optional<bool> by_pk4 =
        f.haptic.pk4 && out.slip_pk4
            ? std::optional<bool>(*f.haptic.pk4 > *out.slip_pk4)
            : std::nullopt;
    const std::optional<bool> by_pose =
        f.visual.return_deg ? std::optional<bool>(*f.visual.return_deg >
                                                  options.return_tolerance_deg)
                            : std::nullopt;
    if (by_pk4.value_or(false) || by_pose.value_or(false)) {
      f.slip = true;
    } else if (by_pk4 && by_pose) {
      f.slip = false;
    }
  }
  return out;
}

const FingerFeatures* find_finger(const PushFeatures& push,
                                  const std::string& finger) {
  for (const FingerFeatures& f : push.fingers) {
    if (f.finger == finger) return &f;
  }
  return nullptr;
}

std::string push_table_csv(const SessionFeatures& features) {
  // The optional push-log columns the reader knows by name come first, as in
  // `pushlab synth --table-only`: repeat, label, spring_disp_mm (if given).
  bool has_spring = false;
  for (const PushFeatures& f : features.pushes) {
    has_spring = has_spring || f.push.spring_disp_mm.has_value();
  }
  std::vector<std::string> header = push_table_columns();
  if (features.spring_finger) header.push_back("spring_pdc");
  header.push_back("reason");
  header.insert(header.end(), {"repeat", "label"});
  if (has_spring) header.push_back("spring_disp_mm");
  header.insert(header.end(), features.carried_columns.begin(),
                features.carried_columns.end());
  CsvWriter csv(header);
  auto flag = [](const std::optional<bool>& b) -> std::string {
    return b ? (*b ? "1" : "0") : "";
  };
  for (const PushFeatures& f : features.pushes) {
    const PushCommand& p = f.push;
    const HapticFeatures& h = f.haptic;
    const VisualFeatures& v = f.visual;
    auto vr = [&](int k) -> std::optional<double> {
      if (!v.rotation_vector) return std::nullopt;
      return (*v.rotation_vector)[k];
    };
    csv.cell(features.session)
        .cell(p.push_id)
        .cell(p.sequence)
        .cell(p.theta_deg)
        .cell(p.alpha_deg)
        .cell(p.distance_mm)
        .cell(p.t_start)
        .cell(h.pk1)
        .cell(h.pk2)
        .cell(h.pk3)
        .cell(h.pk4)
        .cell(vr(0))
        .cell(vr(1))
        .cell(vr(2))
        .cell(v.rot_deg)
        .cell(v.delta_deg)
        .cell(v.yaw_deg)
        .cell(v.pitch_deg)
        .cell(v.roll_deg)
        .cell(v.trans_mm)
        .cell(v.tracked_frac)
        .cell(h.haptic_ok ? 1 : 0)
        .cell(v.visual_ok ? 1 : 0)
        .cell(flag(f.slip));
    for (int k = 0; k < 3; ++k) {
      csv.cell(v.rotation_vector_sd
                   ? std::optional<double>((*v.rotation_vector_sd)[k])
                   : std::nullopt);
    }
    csv.cell(v.rot_sd_deg).cell(v.delta_sd_deg).cell(v.trans_sd_mm);
    if (features.spring_finger) {
      const FingerFeatures* spring = find_finger(f, *features.spring_finger);
      csv.cell(spring ? spring->pdc_peak : std::nullopt);
    }
    csv.cell(f.reason);
    if (p.repeat) {
      csv.cell(*p.repeat);
    } else {
      csv.cell(std::string());
    }
    csv.cell(p.label);
    if (has_spring) csv.cell(p.spring_disp_mm);
    for (const std::string& c : p.carried) csv.cell(c);
    csv.end_row();
  }
  return csv.text();
}

std::string track_table_csv(const Track& track) {
  CsvWriter csv({"frame", "t", "detected", "rx", "ry", "rz", "tx", "ty", "tz",
                 "reproj_px", "margin", "rx_sd", "ry_sd", "rz_sd", "tx_sd",
                 "ty_sd", "tz_sd"});
  const std::optional<double> none;
  for (const TrackedFrame& f : track.frames) {
    csv.cell(static_cast<long long>(f.frame))
        .cell(f.t)
        .cell(f.detected ? 1 : 0);
    if (f.detected) {
      const Eigen::Vector3d r = rotation_vector(f.rotation);
      csv.cell(r.x()).cell(r.y()).cell(r.z());
      csv.cell(f.position_m.x()).cell(f.position_m.y()).cell(f.position_m.z());
      csv.cell(f.reproj_px).cell(f.margin);
      for (int k = 0; k < 3; ++k) csv.cell(f.rotation_sd_rad[k]);
      // A position sd of zero was not estimated.
      for (int k = 0; k < 3; ++k) {
        const double sd = f.position_sd_m[k];
        csv.cell(sd > 0 ? std::optional<double>(sd) : none);
      }
    } else {
      for (int k = 0; k < 14; ++k) csv.cell(none);
    }
    csv.end_row();
  }
  return csv.text();
}

}  // namespace pushlab
