#include "pushlab/track/temporal_smoothing.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "pushlab/stats/local_polynomial.h"
#include "pushlab/track/so3.h"

namespace pushlab {
namespace {

// One coordinate of one frame smoothed: the fit's value, its variance and
// the measurement's squared residual about the fit over that residual's
// variance (for the sd calibration).
struct CoordinateFit {
  bool ok = false;
  double value = 0;
  double variance = 0;  // NaN when a measurement's sd is unknown (zero)
  double spread = 0;    // sum_j l_j sd_j: the sd of an error all share
  double residual_variance = 0;  // of measurement - fit
  double z2 = NAN;
};

// Weights kernel / sd^2, or the kernel alone where an sd is unknown;
// y[self] is the measurement at the frame being smoothed.
CoordinateFit fit_coordinate(const std::vector<double>& dt,
                             const std::vector<double>& kernel,
                             const std::vector<double>& y,
                             const std::vector<double>& sd, size_t self,
                             int degree) {
  const bool known =
      std::all_of(sd.begin(), sd.end(), [](double s) { return s > 0; });
  std::vector<double> w(kernel);
  if (known) {
    for (size_t j = 0; j < w.size(); ++j) w[j] /= sd[j] * sd[j];
  }
  const std::vector<double> row = local_fit_row(dt, w, degree);
  CoordinateFit fit;
  if (row.empty()) return fit;
  fit.ok = true;
  double residual_variance = 0;
  for (size_t j = 0; j < row.size(); ++j) {
    fit.value += row[j] * y[j];
    fit.variance += row[j] * row[j] * sd[j] * sd[j];
    fit.spread += row[j] * sd[j];
    // measurement - fit = (1 - l_self) y_self - sum_{j != self} l_j y_j.
    const double l = j == self ? 1 - row[j] : row[j];
    residual_variance += l * l * sd[j] * sd[j];
  }
  fit.residual_variance = residual_variance;
  if (!known) {
    fit.variance = NAN;
  } else if (residual_variance > 1e-6 * sd[self] * sd[self]) {
    // Where the fit passes through the measurement (l_self = 1, the others
    // 0: a segment's end) the residual is rounding error over a variance of
    // ~1e-42, a z^2 of 1e9 that made the bias and sd of the frames beside it
    // millimetres on a still object; it says nothing and stays NaN.
    const double r = y[self] - fit.value;
    fit.z2 = r * r / residual_variance;
  }
  return fit;
}

// The squared normalised residuals' median over that of a chi-square with
// one degree of freedom (0.455): about 1 when the sd are right and the
// errors independent; NaN below 20 residuals.
double residual_ratio(std::vector<double>& z2) {
  if (z2.size() < 20) return NAN;
  std::nth_element(z2.begin(), z2.begin() + z2.size() / 2, z2.end());
  return z2[z2.size() / 2] / 0.455;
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

namespace {

// The smoothed coordinates of one frame: 0..2 the rotation vector relative
// to the frame's own measurement, 3..5 the position.
struct FrameFit {
  bool ok = false;
  Eigen::Vector3d v_hat = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_hat = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 6, 1> sd = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> spread = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> residual_variance =
      Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> z2 = Eigen::Matrix<double, 6, 1>::Constant(NAN);
};

FrameFit fit_frame(const std::vector<TrackedFrame>& measured,
                   const std::vector<size_t>& near, size_t centre,
                   const std::vector<double>& dt,
                   const std::vector<double>& kernel, int degree) {
  FrameFit out;
  const size_t m = near.size();
  size_t self = 0;
  std::vector<Eigen::Vector3d> v(m);
  for (size_t j = 0; j < m; ++j) {
    if (near[j] == centre) self = j;
    v[j] = log_rotation(measured[centre].rotation.transpose() *
                        measured[near[j]].rotation);
  }
  std::vector<double> y(m), sd(m);
  for (int c = 0; c < 6; ++c) {
    for (size_t j = 0; j < m; ++j) {
      const TrackedFrame& f = measured[near[j]];
      y[j] = c < 3 ? v[j][c] : f.position_m[c - 3];
      // A rotation sd is always estimated (floored against zero weight);
      // a position sd of zero means unknown.
      sd[j] =
          c < 3 ? std::max(1e-6, f.rotation_sd_rad[c]) : f.position_sd_m[c - 3];
    }
    const CoordinateFit fit = fit_coordinate(dt, kernel, y, sd, self, degree);
    if (!fit.ok) return out;
    (c < 3 ? out.v_hat[c] : out.p_hat[c - 3]) = fit.value;
    out.sd[c] = std::isfinite(fit.variance) ? std::sqrt(fit.variance) : 0;
    out.spread[c] = std::isfinite(fit.variance) ? fit.spread : 0;
    out.z2[c] = fit.z2;
    out.residual_variance[c] = fit.residual_variance;
  }
  out.ok = true;
  return out;
}

double median_gap(const std::vector<TrackedFrame>& frames,
                  const std::vector<size_t>& idx) {
  std::vector<double> gaps;
  for (size_t a = 1; a < idx.size(); ++a) {
    gaps.push_back(frames[idx[a]].t - frames[idx[a - 1]].t);
  }
  if (gaps.empty()) return 0;
  std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
  return gaps[gaps.size() / 2];
}

// Per coordinate, whether the smoothed track around frame idx[a] moves less
// than the frame's measurement sd from the previous to the next frame: a
// frame still enough that its residual shows no fit bias.
Eigen::Matrix<bool, 6, 1> still_frame(const std::vector<TrackedFrame>& frames,
                                      const std::vector<TrackedFrame>& measured,
                                      const std::vector<FrameFit>& fits,
                                      const std::vector<size_t>& idx,
                                      size_t a) {
  Eigen::Matrix<bool, 6, 1> still = Eigen::Matrix<bool, 6, 1>::Constant(false);
  if (a == 0 || a + 1 >= idx.size() || !fits[idx[a - 1]].ok ||
      !fits[idx[a + 1]].ok) {
    return still;
  }
  const TrackedFrame& prev = frames[idx[a - 1]];
  const TrackedFrame& next = frames[idx[a + 1]];
  const Eigen::Vector3d turn =
      log_rotation(prev.rotation.transpose() * next.rotation);
  const Eigen::Vector3d move = next.position_m - prev.position_m;
  const TrackedFrame& m = measured[idx[a]];
  for (int c = 0; c < 3; ++c) {
    still[c] = std::abs(turn[c]) < m.rotation_sd_rad[c];
    still[c + 3] = std::abs(move[c]) < m.position_sd_m[c];
  }
  return still;
}

// The positions [first, last) in idx (frames in time order) of the frames
// closer than h to t: the only ones a tricube kernel of half width h
// weighs (a hair wider, so that rounding leaves the kernel to decide).
std::pair<size_t, size_t> within(const std::vector<TrackedFrame>& frames,
                                 const std::vector<size_t>& idx, double t,
                                 double h) {
  const double reach = h * (1 + 1e-9);
  const auto first =
      std::partition_point(idx.begin(), idx.end(),
                           [&](size_t i) { return frames[i].t < t - reach; });
  const auto last = std::partition_point(
      first, idx.end(), [&](size_t i) { return frames[i].t <= t + reach; });
  return {static_cast<size_t>(first - idx.begin()),
          static_cast<size_t>(last - idx.begin())};
}

// The smoothed frames of one segment, each with its FrameFit.
void smooth_segment(const std::vector<TrackedFrame>& measured,
                    const std::vector<size_t>& idx,
                    const SmoothingKernel& kernel_used,
                    std::vector<TrackedFrame>& frames,
                    std::vector<FrameFit>& fits) {
  for (size_t a = 0; a < idx.size(); ++a) {
    const TrackedFrame& centre = measured[idx[a]];
    std::vector<size_t> near;
    std::vector<double> dt, kernel;
    const auto [first, last] =
        within(measured, idx, centre.t, kernel_used.half_window_s);
    for (size_t b = first; b < last; ++b) {
      const double d = measured[idx[b]].t - centre.t;
      const double k = tricube(d / kernel_used.half_window_s);
      if (k <= 0) continue;
      near.push_back(idx[b]);
      dt.push_back(d);
      kernel.push_back(k);
    }
    if (near.size() < 3) continue;
    FrameFit fit =
        fit_frame(measured, near, idx[a], dt, kernel, kernel_used.degree);
    if (!fit.ok) continue;
    TrackedFrame& f = frames[idx[a]];
    f.rotation = centre.rotation * exp_rotation(fit.v_hat);
    f.position_m = fit.p_hat;
    f.smoothing = kernel_used;
    fits[idx[a]] = fit;
  }
}

// Per coordinate, the kernel-weighted mean of the normalised squared
// residuals around frame idx[a] and their effective number (Kish's,
// (sum k)^2 / sum k^2; 0 where there are none).
struct LocalRatio {
  Eigen::Matrix<double, 6, 1> mean = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> count = Eigen::Matrix<double, 6, 1>::Zero();
};

LocalRatio local_ratio(const std::vector<TrackedFrame>& frames,
                       const std::vector<FrameFit>& fits,
                       const std::vector<size_t>& idx, size_t a) {
  // Over four times the smoothing window (6-40 residuals' worth): the
  // noise of the mean is what local_calibration discounts, and it shrinks
  // each frame's reading toward its class's less than over twice the window
  // (rendered sessions' vr_z z-score sd 0.84 instead of 0.81; a track half
  // shared, half independent, pose_uncertainty_test, 0.79 instead of 0.74).
  const double h = 4 * frames[idx[a]].smoothing.half_window_s;
  Eigen::Matrix<double, 6, 1> sum = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> weight = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> weight2 = Eigen::Matrix<double, 6, 1>::Zero();
  const auto [first, last] = within(frames, idx, frames[idx[a]].t, h);
  for (size_t b = first; b < last; ++b) {
    const FrameFit& fit = fits[idx[b]];
    const double k = tricube((frames[idx[b]].t - frames[idx[a]].t) / h);
    if (k <= 0 || !fit.ok) continue;
    for (int c = 0; c < 6; ++c) {
      if (!std::isfinite(fit.z2[c])) continue;
      sum[c] += k * fit.z2[c];
      weight[c] += k;
      weight2[c] += k * k;
    }
  }
  LocalRatio out;
  for (int c = 0; c < 6; ++c) {
    if (weight[c] > 0) {
      out.mean[c] = sum[c] / weight[c];
      out.count[c] = weight[c] * weight[c] / weight2[c];
    }
  }
  return out;
}

// What one coordinate's local ratio m (of n residuals) says, against the
// ratio `typical` of the track's frames like it (still or moving) and the
// calibration's q (at least 1): the part of the errors the window's frames
// share, and the fit's squared bias over the residual variance. Within its
// own noise of `typical` (a mean of n chi-square(1) values has sd
// q sqrt(2 / n)) m says nothing new; only what lies beyond counts. Reading
// m's noise as sharing or bias would overstate every sd, since both raise it.
struct LocalCalibration {
  double shared = 0;
  double bias_ratio = 0;
};

LocalCalibration local_calibration(double m, double n, double typical,
                                   double q) {
  double ratio = typical;
  if (n > 0 && std::isfinite(m)) {
    const double noise = q * std::sqrt(2 / n);
    if (m > typical + noise) ratio = m - noise;
    if (m < typical - noise) ratio = m + noise;
  }
  LocalCalibration out;
  out.shared = std::clamp(1 - ratio / q, 0.0, 1.0);
  out.bias_ratio = std::max(0.0, ratio - q);
  return out;
}

}  // namespace

void smooth_track(std::vector<TrackedFrame>& frames,
                  const SmoothingOptions& o) {
  const std::vector<TrackedFrame> measured = frames;
  smooth_track(frames, measured, o);
}

void smooth_track(std::vector<TrackedFrame>& frames,
                  const std::vector<TrackedFrame>& measured,
                  const SmoothingOptions& o) {
  std::vector<FrameFit> fits(frames.size());
  // Per coordinate: normalised squared residuals of the measurements about
  // the fit, of every frame, of the still and of the moving frames, for the
  // calibration.
  std::vector<double> z2[6], z2_still[6], z2_moving[6];
  std::vector<Eigen::Matrix<bool, 6, 1>> still(
      frames.size(), Eigen::Matrix<bool, 6, 1>::Constant(false));
  std::vector<std::vector<size_t>> segments;
  for (const auto& [begin, end] : track_segments(measured, o)) {
    std::vector<size_t>& idx = segments.emplace_back();
    for (size_t i = begin; i < end; ++i) {
      if (measured[i].detected) idx.push_back(i);
    }
    const double gap = median_gap(measured, idx);
    const double half_window =
        std::max(o.half_window_s, o.min_half_window_frames * gap);
    const long id = static_cast<long>(segments.size()) - 1;
    smooth_segment(measured, idx, {id, half_window, gap, o.degree}, frames,
                   fits);
    for (size_t a = 0; a < idx.size(); ++a) {
      const FrameFit& fit = fits[idx[a]];
      if (!fit.ok) continue;
      still[idx[a]] = still_frame(frames, measured, fits, idx, a);
      for (int c = 0; c < 6; ++c) {
        if (!std::isfinite(fit.z2[c])) continue;
        z2[c].push_back(fit.z2[c]);
        (still[idx[a]][c] ? z2_still : z2_moving)[c].push_back(fit.z2[c]);
      }
    }
  }
  // The still frames' residuals against the sd: larger, the sd is
  // optimistic (inflate by their ratio). Each smoothed frame then reads the
  // residuals around it against that: smaller, the errors of neighbouring
  // frames share a part that the fit does not average out; larger, the fit
  // is biased there (the object moves faster than it follows).
  Eigen::Matrix<double, 6, 1> inflation = Eigen::Matrix<double, 6, 1>::Ones();
  Eigen::Matrix<bool, 6, 1> calibrated =
      Eigen::Matrix<bool, 6, 1>::Constant(false);
  // The typical ratio of still and of moving frames (either that of all
  // frames when it has fewer than 20).
  Eigen::Matrix<double, 6, 1> typical_still =
      Eigen::Matrix<double, 6, 1>::Constant(NAN);
  Eigen::Matrix<double, 6, 1> typical_moving = typical_still;
  if (o.calibrate_sd) {
    for (int c = 0; c < 6; ++c) {
      const double all = residual_ratio(z2[c]);
      if (!std::isfinite(all)) continue;
      typical_still[c] = residual_ratio(z2_still[c]);
      if (!std::isfinite(typical_still[c])) typical_still[c] = all;
      typical_moving[c] = residual_ratio(z2_moving[c]);
      if (!std::isfinite(typical_moving[c])) typical_moving[c] = all;
      inflation[c] = std::sqrt(std::max(1.0, typical_still[c]));
      calibrated[c] = true;
    }
  }
  for (const std::vector<size_t>& idx : segments) {
    for (size_t a = 0; a < idx.size(); ++a) {
      const size_t i = idx[a];
      if (!fits[i].ok) continue;
      const LocalRatio local = local_ratio(frames, fits, idx, a);
      Eigen::Matrix<double, 6, 1> shared = Eigen::Matrix<double, 6, 1>::Zero();
      Eigen::Matrix<double, 6, 1> sd;
      sd << measured[i].rotation_sd_rad, measured[i].position_sd_m;
      sd = sd.cwiseProduct(inflation);
      for (int c = 0; c < 6; ++c) {
        if (!(fits[i].sd[c] > 0)) continue;
        const double q = inflation[c] * inflation[c];
        // Too few residuals to tell: the errors are taken as shared, so
        // the smoothing does not lower the sd (the calibrated tracks of
        // rendered sessions show ~1; treating them as independent
        // understated a hand-held camera's sd by a fifth).
        LocalCalibration k{1.0, 0.0};
        if (calibrated[c]) {
          k = local_calibration(
              local.mean[c], local.count[c],
              still[i][c] ? typical_still[c] : typical_moving[c], q);
        } else if (!o.calibrate_sd) {
          k.shared = 0;
        }
        shared[c] = k.shared;
        const double a2 = fits[i].spread[c] * fits[i].spread[c];
        const double b2 = fits[i].sd[c] * fits[i].sd[c];
        sd[c] = std::sqrt(q * (k.shared * a2 + (1 - k.shared) * b2) +
                          k.bias_ratio * fits[i].residual_variance[c]);
      }
      frames[i].smoothing.shared = shared;
      frames[i].rotation_sd_rad = sd.head<3>();
      frames[i].position_sd_m = sd.tail<3>();
    }
  }
  // A frame not smoothed keeps its measurement's sd (inflated).
  for (size_t i = 0; i < frames.size(); ++i) {
    if (!frames[i].detected || fits[i].ok) continue;
    frames[i].rotation_sd_rad =
        measured[i].rotation_sd_rad.cwiseProduct(inflation.head<3>());
    frames[i].position_sd_m =
        measured[i].position_sd_m.cwiseProduct(inflation.tail<3>());
  }
}

}  // namespace pushlab
