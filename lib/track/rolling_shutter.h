#pragma once

// A rolling shutter reads the rows of a frame one after the other, so a
// moving tag is imaged sheared: each row where it was when that row was
// read. The photometric refinement gives each pose's first-order change
// with the shear (PhotometricResult::shear); once the track is
// known, the tag's image velocity gives the shear and the pose is moved to
// the time the row through the principal point is read (docs/methods.md,
// "Rolling shutter").

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "pushlab/track/track.h"

namespace pushlab {

// The tag centre's image velocity at frame i (normalised image units per
// second), from its detected neighbours in the track: the central
// difference when both are there, else the one-sided; none without a
// neighbour within max_gap_s.
std::optional<Eigen::Vector2d> tag_image_velocity(
    const std::vector<TrackedFrame>& frames, size_t i,
    const Eigen::Vector3d& object_offset_m, double max_gap_s);

// What moves a refined pose to the principal row's time for a true shear
// s: sensitivity (s - applied) + offset (PhotometricResult).
struct ShearCorrection {
  Eigen::Matrix<double, 6, 2> sensitivity = Eigen::Matrix<double, 6, 2>::Zero();
  Eigen::Vector2d applied = Eigen::Vector2d::Zero();
  Eigen::Matrix<double, 6, 1> offset = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> change(const Eigen::Vector2d& s) const {
    return sensitivity * (s - applied) + offset;
  }
};

// The shear to move frame i's pose by: the tag's image velocity there times
// the line delay, or without a velocity the shear its refinement modelled.
Eigen::Vector2d frame_shear(const std::vector<TrackedFrame>& frames, size_t i,
                            const ShearCorrection& correction,
                            const Eigen::Vector3d& object_offset_m,
                            double line_delay_s, double max_gap_s);

// Moves one pose (object rotation, object position) by the change its
// refinement's shear correction gives; false (and the pose left) when the
// change is not finite.
bool move_to_principal_row(Eigen::Matrix3d& rotation,
                           Eigen::Vector3d& position_m,
                           const Eigen::Matrix<double, 6, 1>& change,
                           const Eigen::Vector3d& object_offset_m);

// Moves every frame that has a correction to the time its principal row is
// read: (omega, dt) = correction.change(velocity * line_delay_s), the
// rotation R Exp(omega) in the object frame and the tag centre t + dt; a
// frame without a velocity by change(applied), the shear its refinement
// modelled. The velocities are all taken before any frame moves. Returns the
// frames moved.
long correct_rolling_shutter(
    std::vector<TrackedFrame>& frames,
    const std::vector<std::optional<ShearCorrection>>& corrections,
    const Eigen::Vector3d& object_offset_m, double line_delay_s,
    double max_gap_s);

}  // namespace pushlab
