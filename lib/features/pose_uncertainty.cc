#include "pushlab/features/pose_uncertainty.h"

#include <Eigen/Geometry>
#include <cmath>
#include <map>

#include "pushlab/features/rotation.h"
#include "pushlab/stats/local_polynomial.h"
#include "pushlab/track/so3.h"

namespace pushlab {
namespace {

// Lag (in frame intervals) of two frames of one segment; -1 if unrelated.
long segment_lag(const TrackedFrame& a, const TrackedFrame& b) {
  const SmoothingKernel& k = a.smoothing;
  if (k.segment < 0 || k.segment != b.smoothing.segment ||
      !(k.frame_interval_s > 0)) {
    return -1;
  }
  return std::lround(std::abs(a.t - b.t) / k.frame_interval_s);
}

// Per axis, the correlation of two smoothed frames' errors, with the
// kernel's autocovariance computed once per segment. A measurement error
// part shared by frames whose windows overlap (correlation rho, SmoothingKernel
// ::shared, per frame) is shared by two smoothed frames in proportion o to the
// overlap of their windows. A smoothed frame's error is then a shared part,
// a fraction alpha = rho / (rho + (1 - rho) R_0) of its variance, and an
// averaged one: corr = sqrt(alpha_a alpha_b) o + sqrt((1 - alpha_a)
// (1 - alpha_b)) R_k / R_0, which is (rho o + (1 - rho) R_k) / (rho +
// (1 - rho) R_0) for equal rho and, unlike that formula with the pair's mean
// rho, a valid correlation (positive semi-definite over the frames) when the
// frames' rho differ.
double shared_fraction(double rho, double r0) {
  return rho / (rho + (1 - rho) * r0);
}

class CorrelationCache {
 public:
  explicit CorrelationCache(int first) : first_(first) {}

  Eigen::Vector3d operator()(const TrackedFrame& a, const TrackedFrame& b) {
    if (a.frame == b.frame) return Eigen::Vector3d::Ones();
    const long lag = segment_lag(a, b);
    if (lag < 0) return Eigen::Vector3d::Zero();
    const SmoothingKernel& k = a.smoothing;
    const double half = k.half_window_s / k.frame_interval_s;
    std::vector<double>& r = by_segment_[k.segment];
    if (r.empty()) {
      r = local_fit_autocovariance(half, k.degree,
                                   2 * static_cast<int>(std::ceil(half)) + 1);
    }
    const double r_lag = lag < static_cast<long>(r.size()) ? r[lag] : 0.0;
    const double overlap = std::max(0.0, 1 - lag / (2 * half));
    Eigen::Vector3d out;
    for (int c = 0; c < 3; ++c) {
      const double alpha_a = shared_fraction(k.shared[first_ + c], r[0]);
      const double alpha_b =
          shared_fraction(b.smoothing.shared[first_ + c], r[0]);
      out[c] = std::sqrt(alpha_a * alpha_b) * overlap +
               std::sqrt((1 - alpha_a) * (1 - alpha_b)) * r_lag / r[0];
    }
    return out;
  }

 private:
  int first_;  // 0: rotation, 3: position
  std::map<long, std::vector<double>> by_segment_;
};

template <typename Sd>
Eigen::Vector3d error_covariance(const FrameCombination& a,
                                 const FrameCombination& b, int first, Sd sd) {
  CorrelationCache rho(first);
  Eigen::Vector3d cov = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < a.frames.size(); ++i) {
    for (size_t k = 0; k < b.frames.size(); ++k) {
      const Eigen::Vector3d r = rho(*a.frames[i], *b.frames[k]);
      cov += a.weights[i] * b.weights[k] *
             r.cwiseProduct(sd(*a.frames[i])).cwiseProduct(sd(*b.frames[k]));
    }
  }
  return cov;
}

}  // namespace

Eigen::Vector3d rotation_error_covariance(const FrameCombination& a,
                                          const FrameCombination& b) {
  return error_covariance(
      a, b, 0, [](const TrackedFrame& f) { return f.rotation_sd_rad; });
}

Eigen::Vector3d position_error_covariance(const FrameCombination& a,
                                          const FrameCombination& b) {
  return error_covariance(
      a, b, 3, [](const TrackedFrame& f) { return f.position_sd_m; });
}

Eigen::Matrix3d inverse_right_jacobian(const Eigen::Vector3d& v) {
  const double theta = v.norm();
  const Eigen::Matrix3d s = skew(v);
  if (theta < 1e-6) return Eigen::Matrix3d::Identity() + 0.5 * s;
  const double c = 1 / (theta * theta) -
                   (1 + std::cos(theta)) / (2 * theta * std::sin(theta));
  return Eigen::Matrix3d::Identity() + 0.5 * s + c * s * s;
}

Eigen::Matrix3d rotation_vector_covariance(const Eigen::Vector3d& v_r,
                                           const FrameCombination& reference,
                                           const TrackedFrame& at) {
  // (R_ref Exp(w_ref))^T R Exp(w) = Exp(V_r) Exp(w - R_V^T w_ref), R_V =
  // Exp(V_r): the error e = w - R_V^T w_ref, and V_r moves by J_r^-1 e.
  const FrameCombination single{{&at}, {1.0}};
  const Eigen::Matrix3d at_cov =
      rotation_error_covariance(single, single).asDiagonal();
  const Eigen::Matrix3d ref_cov =
      rotation_error_covariance(reference, reference).asDiagonal();
  const Eigen::Matrix3d cross =
      rotation_error_covariance(single, reference).asDiagonal();
  const Eigen::Matrix3d r_v = rotation_matrix(v_r);
  const Eigen::Matrix3d e = at_cov + r_v.transpose() * ref_cov * r_v -
                            cross * r_v - r_v.transpose() * cross;
  const Eigen::Matrix3d j = inverse_right_jacobian(v_r);
  return j * e * j.transpose();
}

}  // namespace pushlab
