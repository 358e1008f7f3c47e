#pragma once

#include <Eigen/Core>
#include <vector>

namespace pushlab {

// Chordal L2 mean of rotations: the rotation nearest (Frobenius) to their
// sum, by SVD projection onto SO(3). Identity for an empty list.
Eigen::Matrix3d chordal_mean_rotation(
    const std::vector<Eigen::Matrix3d>& rotations);

// log: SO(3) -> so(3) as a rotation vector (axis x angle, |v| <= pi).
Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& r);
// exp: rotation vector -> rotation matrix.
Eigen::Matrix3d rotation_matrix(const Eigen::Vector3d& v);

// Tait-Bryan z-y'-x'' angles (yaw, pitch, roll) in radians, with
// R = Rz(yaw) Ry(pitch) Rx(roll) and pitch in [-pi/2, pi/2].
Eigen::Vector3d tait_bryan_zyx_angles(const Eigen::Matrix3d& r);

}  // namespace pushlab
