#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>

namespace pushlab {

// The generator's own implementation of docs/methods.md section 1, applied to
// the noise-free signals it synthesised. It is deliberately independent of the
// extraction code (lib/haptic, lib/features) that it is used to test.
struct TruthSignals {
  std::vector<double> biotac_t;  // session clock
  std::vector<double> push_pdc;  // raw PDC of the push finger
  std::vector<double> frame_t;
  std::vector<Eigen::Matrix3d> frame_rotation;  // object in camera
  std::vector<Eigen::Vector3d> frame_position_m;
};

struct TruthTiming {
  std::array<double, 2> baseline_s{-0.3, 0.0};
  std::array<double, 4> samples_s{0.0, 1.7, 3.5, 7.0};
  std::array<double, 2> window_s{0.0, 7.0};
};

struct TruthFeatures {
  std::optional<double> pk1, pk2, pk3, pk4;
  std::optional<Eigen::Vector3d> vr;
  std::optional<double> rot_deg, delta_deg, yaw_deg, pitch_deg, roll_deg;
  std::optional<double> trans_mm;
};

TruthFeatures compute_truth_features(const TruthSignals& signals, double t0,
                                     const TruthTiming& timing,
                                     const Eigen::Vector3d& expected_axis);

// Chordal L2 mean of rotations (SVD projection of the summed matrices).
Eigen::Matrix3d average_rotation(const std::vector<Eigen::Matrix3d>& rotations);
// Tait-Bryan z-y'-x'' angles (yaw, pitch, roll), radians.
Eigen::Vector3d tait_bryan_zyx(const Eigen::Matrix3d& r);

}  // namespace pushlab
