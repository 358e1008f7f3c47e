#include "pushlab/track/temporal_smoothing.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace pushlab {
namespace {

Eigen::Vector3d log_rotation(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.axis() * aa.angle();
}

Eigen::Matrix3d exp_rotation(const Eigen::Vector3d& v) {
  const double angle = v.norm();
  if (angle < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

// Weights of the local polynomial fit at t0 (the smoother's row of the hat
// matrix): estimate = sum_j l_j y_j. Empty when under-determined.
std::vector<double> local_fit_row(const std::vector<double>& dt,
                                  const std::vector<double>& w, int degree) {
  const int m = static_cast<int>(dt.size());
  int p = std::min(degree, m - 1) + 1;
  if (p < 1) return {};
  Eigen::MatrixXd x(m, p);
  for (int j = 0; j < m; ++j) {
    double power = 1;
    for (int k = 0; k < p; ++k, power *= dt[j]) x(j, k) = power;
  }
  const Eigen::VectorXd wv = Eigen::Map<const Eigen::VectorXd>(w.data(), m);
  const Eigen::MatrixXd xtw = x.transpose() * wv.asDiagonal();
  const Eigen::MatrixXd normal = xtw * x;
  Eigen::LDLT<Eigen::MatrixXd> ldlt(normal);
  if (ldlt.info() != Eigen::Success || ldlt.rcond() < 1e-12) return {};
  // Row 0 of (X^T W X)^-1 X^T W: the value at dt = 0.
  const Eigen::VectorXd e0 = Eigen::VectorXd::Unit(p, 0);
  const Eigen::VectorXd a = ldlt.solve(e0);
  const Eigen::VectorXd row = xtw.transpose() * a;
  return std::vector<double>(row.data(), row.data() + m);
}

double tricube(double u) {
  const double a = 1 - std::abs(u) * std::abs(u) * std::abs(u);
  return a > 0 ? a * a * a : 0;
}

}  // namespace

std::vector<std::pair<size_t, size_t>> track_segments(
    const std::vector<TrackedFrame>& frames, const SmoothingOptions& o) {
  std::vector<std::pair<size_t, size_t>> segments;
  size_t start = 0, last = 0;
  bool open = false;
  for (size_t i = 0; i < frames.size(); ++i) {
    if (!frames[i].detected) continue;
    if (open) {
      const TrackedFrame& a = frames[last];
      const TrackedFrame& b = frames[i];
      const double dt = b.t - a.t;
      const double angle_deg =
          Eigen::AngleAxisd(a.rotation.transpose() * b.rotation).angle() * 180 /
          M_PI;
      const double move_mm = 1000 * (b.position_m - a.position_m).norm();
      if (dt > o.max_gap_s ||
          angle_deg > o.max_jump_deg + o.max_rate_deg_s * dt ||
          move_mm > o.max_jump_mm + o.max_speed_mm_s * dt) {
        segments.emplace_back(start, last + 1);
        open = false;
      }
    }
    if (!open) start = i, open = true;
    last = i;
  }
  if (open) segments.emplace_back(start, last + 1);
  return segments;
}

void smooth_track(std::vector<TrackedFrame>& frames,
                  const SmoothingOptions& o) {
  const std::vector<TrackedFrame> measured = frames;
  // Per axis: normalised squared residuals of the measurements about the
  // fit, for the sd calibration.
  std::vector<double> z2[3];
  std::vector<Eigen::Vector3d> smoothed_sd(frames.size(),
                                           Eigen::Vector3d::Zero());
  for (const auto& [begin, end] : track_segments(measured, o)) {
    std::vector<size_t> idx;
    for (size_t i = begin; i < end; ++i) {
      if (measured[i].detected) idx.push_back(i);
    }
    std::vector<double> gaps;
    for (size_t a = 1; a < idx.size(); ++a) {
      gaps.push_back(measured[idx[a]].t - measured[idx[a - 1]].t);
    }
    double half_window = o.half_window_s;
    if (!gaps.empty()) {
      std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2,
                       gaps.end());
      half_window = std::max(half_window,
                             o.min_half_window_frames * gaps[gaps.size() / 2]);
    }
    for (size_t a = 0; a < idx.size(); ++a) {
      const TrackedFrame& centre = measured[idx[a]];
      std::vector<size_t> near;
      std::vector<double> dt, kernel;
      for (size_t b = 0; b < idx.size(); ++b) {
        const double d = measured[idx[b]].t - centre.t;
        const double k = tricube(d / half_window);
        if (k <= 0) continue;
        near.push_back(idx[b]);
        dt.push_back(d);
        kernel.push_back(k);
      }
      if (near.size() < 3) continue;
      // Rotation: each component on its own, weights kernel / sd^2.
      Eigen::Vector3d v_hat, sd_hat;
      bool ok = true;
      for (int axis = 0; axis < 3 && ok; ++axis) {
        std::vector<double> w(near.size());
        for (size_t j = 0; j < near.size(); ++j) {
          const double sd =
              std::max(1e-6, measured[near[j]].rotation_sd_rad[axis]);
          w[j] = kernel[j] / (sd * sd);
        }
        const std::vector<double> row = local_fit_row(dt, w, o.degree);
        if (row.empty()) {
          ok = false;
          break;
        }
        double value = 0, variance = 0, self = 0;
        for (size_t j = 0; j < near.size(); ++j) {
          const Eigen::Vector3d v = log_rotation(centre.rotation.transpose() *
                                                 measured[near[j]].rotation);
          value += row[j] * v[axis];
          const double sd = measured[near[j]].rotation_sd_rad[axis];
          variance += row[j] * row[j] * sd * sd;
          if (near[j] == idx[a]) self = row[j];
        }
        v_hat[axis] = value;
        sd_hat[axis] = std::sqrt(variance);
        // Measurement minus fit = -value (the centre's own v is 0).
        const double sd = centre.rotation_sd_rad[axis];
        const double expected = std::max(1e-3, 1 - self);
        z2[axis].push_back(value * value / (sd * sd * expected));
      }
      if (!ok) continue;
      std::vector<double> w(kernel);
      const std::vector<double> row = local_fit_row(dt, w, o.degree);
      if (row.empty()) continue;
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      for (size_t j = 0; j < near.size(); ++j) {
        p += row[j] * measured[near[j]].position_m;
      }
      TrackedFrame& f = frames[idx[a]];
      f.rotation = centre.rotation * exp_rotation(v_hat);
      f.position_m = p;
      smoothed_sd[idx[a]] = sd_hat;
    }
  }
  Eigen::Vector3d inflation = Eigen::Vector3d::Ones();
  if (o.calibrate_sd) {
    for (int axis = 0; axis < 3; ++axis) {
      std::vector<double>& v = z2[axis];
      if (v.size() < 20) continue;
      std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
      // Median of a chi-square with one degree of freedom is 0.455.
      inflation[axis] = std::max(1.0, std::sqrt(v[v.size() / 2] / 0.455));
    }
  }
  for (size_t i = 0; i < frames.size(); ++i) {
    if (!frames[i].detected) continue;
    const Eigen::Vector3d sd =
        smoothed_sd[i].allFinite() && smoothed_sd[i].squaredNorm() > 0
            ? smoothed_sd[i]
            : measured[i].rotation_sd_rad;
    frames[i].rotation_sd_rad = sd.cwiseProduct(inflation);
  }
}

}  // namespace pushlab
