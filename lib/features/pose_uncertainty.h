#pragma once

#include <Eigen/Core>
#include <vector>

#include "pushlab/track/track.h"

namespace pushlab {

// A linear combination sum_i weight_i e_i of the frames' pose errors.
struct FrameCombination {
  std::vector<const TrackedFrame*> frames;
  std::vector<double> weights;
};

// Per axis, the covariance of two combinations' errors, sum_ik a_i b_k
// rho_ik sd_i sd_k, rho_ik the correlation of two frames' errors: 1 for the
// same frame; for two smoothed frames of one segment that of their local
// fits, which share measurements and the errors' shared part
// (SmoothingKernel); else 0. From rotation_sd_rad (rad^2, object axes)
// or position_sd_m (m^2, camera axes). The axes are taken as uncorrelated.
Eigen::Vector3d rotation_error_covariance(const FrameCombination& a,
                                          const FrameCombination& b);
Eigen::Vector3d position_error_covariance(const FrameCombination& a,
                                          const FrameCombination& b);

// Inverse right Jacobian of SO(3): exp(v) exp(e) = exp(v + J_r^-1(v) e) to
// first order in e.
Eigen::Matrix3d inverse_right_jacobian(const Eigen::Vector3d& v);

// Covariance of V_r = log(R_ref^T R) (rad^2) from the errors of the
// reference frames' mean and of the frame of R, to first order.
Eigen::Matrix3d rotation_vector_covariance(const Eigen::Vector3d& v_r,
                                           const FrameCombination& reference,
                                           const TrackedFrame& at);

}  // namespace pushlab
