#include "pushlab/synth/truth_features.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "pushlab/stats/angles.h"

namespace pushlab {
namespace {

// PDC at instant t: mean of the samples within +-25 ms, else the linear
// interpolation of the two neighbours; missing across a gap over 100 ms.
std::optional<double> value_at(const std::vector<double>& t,
                               const std::vector<double>& y, double at) {
  const auto lo = std::lower_bound(t.begin(), t.end(), at - 0.025);
  const auto hi = std::upper_bound(t.begin(), t.end(), at + 0.025);
  // Neighbours around the instant decide whether there is a gap.
  const auto after = std::lower_bound(t.begin(), t.end(), at);
  if (after == t.end() || after == t.begin()) {
    if (after != t.end() && *after == at) return y[after - t.begin()];
    return std::nullopt;
  }
  const size_t i1 = after - t.begin(), i0 = i1 - 1;
  if (t[i1] - t[i0] > 0.1) return std::nullopt;
  if (hi > lo) {
    double sum = 0;
    for (auto it = lo; it != hi; ++it) sum += y[it - t.begin()];
    return sum / static_cast<double>(hi - lo);
  }
  const double f = (at - t[i0]) / (t[i1] - t[i0]);
  return y[i0] + f * (y[i1] - y[i0]);
}

}  // namespace

Eigen::Matrix3d average_rotation(
    const std::vector<Eigen::Matrix3d>& rotations) {
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (const auto& r : rotations) sum += r;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(
      sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) =
      (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

Eigen::Vector3d tait_bryan_zyx(const Eigen::Matrix3d& r) {
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  return {yaw, pitch, roll};
}

TruthFeatures compute_truth_features(const TruthSignals& s, double t0,
                                     const TruthTiming& timing,
                                     const Eigen::Vector3d& expected_axis) {
  TruthFeatures f;
  // Haptic: zeroed by the baseline mean, sampled at the four instants.
  double sum = 0;
  int n = 0;
  for (size_t i = 0; i < s.biotac_t.size(); ++i) {
    if (s.biotac_t[i] >= t0 + timing.baseline_s[0] &&
        s.biotac_t[i] <= t0 + timing.baseline_s[1]) {
      sum += s.push_pdc[i];
      ++n;
    }
  }
  if (n > 0) {
    const double baseline = sum / n;
    std::array<std::optional<double>, 4> p;
    for (int k = 0; k < 4; ++k) {
      p[k] = value_at(s.biotac_t, s.push_pdc, t0 + timing.samples_s[k]);
      if (p[k]) *p[k] -= baseline;
    }
    if (p[0] && p[1] && p[2] && p[3]) {
      const auto& sm = timing.samples_s;
      f.pk1 = (*p[1] - *p[0]) / (sm[1] - sm[0]);
      f.pk2 = (*p[2] - *p[1]) / (sm[2] - sm[1]);
      f.pk3 = (*p[3] - *p[2]) / (sm[3] - sm[2]);
      f.pk4 = *p[3];
    }
  }

  // Visual: rotation relative to the reference pose averaged over [-0.5, 0].
  std::vector<Eigen::Matrix3d> ref_rotations;
  Eigen::Vector3d ref_position = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < s.frame_t.size(); ++i) {
    if (s.frame_t[i] >= t0 - 0.5 && s.frame_t[i] <= t0) {
      ref_rotations.push_back(s.frame_rotation[i]);
      ref_position += s.frame_position_m[i];
    }
  }
  if (ref_rotations.empty()) {
    for (size_t i = 0; i < s.frame_t.size(); ++i) {
      if (s.frame_t[i] >= t0) {
        ref_rotations.push_back(s.frame_rotation[i]);
        ref_position = s.frame_position_m[i];
        break;
      }
    }
  } else {
    ref_position /= static_cast<double>(ref_rotations.size());
  }
  if (ref_rotations.empty()) return f;
  const Eigen::Matrix3d r_ref = average_rotation(ref_rotations);

  double best = -1, max_trans = -1;
  Eigen::Matrix3d r_best = Eigen::Matrix3d::Identity();
  Eigen::Vector3d v_best = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < s.frame_t.size(); ++i) {
    if (s.frame_t[i] < t0 + timing.window_s[0] ||
        s.frame_t[i] > t0 + timing.window_s[1]) {
      continue;
    }
    const Eigen::Matrix3d r = r_ref.transpose() * s.frame_rotation[i];
    const Eigen::AngleAxisd aa(r);
    const Eigen::Vector3d v = aa.axis() * aa.angle();
    if (v.norm() > best) {
      best = v.norm();
      v_best = v;
      r_best = r;
    }
    max_trans =
        std::max(max_trans, (s.frame_position_m[i] - ref_position).norm());
  }
  if (best < 0) return f;
  f.vr = v_best;
  f.rot_deg = v_best.norm() * kDegPerRad;
  f.delta_deg = v_best.dot(expected_axis.normalized()) * kDegPerRad;
  const Eigen::Vector3d tb = tait_bryan_zyx(r_best) * kDegPerRad;
  f.yaw_deg = tb[0];
  f.pitch_deg = tb[1];
  f.roll_deg = tb[2];
  f.trans_mm = max_trans * 1000.0;
  return f;
}

}  // namespace pushlab
