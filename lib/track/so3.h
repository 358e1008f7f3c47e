#pragma once

#include <Eigen/Core>

namespace pushlab {

// The rotation group's small toolkit, shared by the smoothing, the bundle
// fusion, the tracker's covariances and the feature propagation.

// [v]x, the matrix of the cross product v x .
Eigen::Matrix3d skew(const Eigen::Vector3d& v);
// log: SO(3) -> so(3) as a rotation vector (axis x angle, |v| <= pi).
Eigen::Vector3d log_rotation(const Eigen::Matrix3d& r);
// exp: rotation vector -> rotation matrix (identity below 1e-15 rad).
Eigen::Matrix3d exp_rotation(const Eigen::Vector3d& v);

}  // namespace pushlab
