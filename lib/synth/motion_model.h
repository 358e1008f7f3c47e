#pragma once

#include <Eigen/Core>
#include <random>

#include "pushlab/synth/protocol.h"

namespace pushlab {

// What one push does, drawn from the laws of the thesis's reported results
// (docs/methods.md sections 2-3) with push-to-push variation. Everything the
// session generator needs to make the signals of that push.
struct PushOutcome {
  // Object rotation at the end of the forward push (rad, object frame) and
  // the object centre's displacement then (mm, object frame).
  Eigen::Vector3d rotation_vector = Eigen::Vector3d::Zero();
  Eigen::Vector3d translation_mm = Eigen::Vector3d::Zero();
  // Rotation and displacement left after the move back (a slip).
  Eigen::Vector3d residual_rotation = Eigen::Vector3d::Zero();
  Eigen::Vector3d residual_translation_mm = Eigen::Vector3d::Zero();
  bool slip = false;

  // Push-finger PDC shape targets (Fig. 4.10): rising speed, second-phase
  // slope, residual (counts/s, counts/s, counts), and a mid-push valley depth.
  double pk1 = 0;
  double pk2 = 0;
  double pk4 = 0;
  double valley = 0;

  // Spring-support finger: displacement (mm) and zeroed PDC at the end of
  // the push, following the stiffness law PDC = 6.76 x - 7 (section 4.6.2).
  double spring_disp_mm = 0;
  double spring_pdc = 0;
};

// The noise-free laws, for tests and for --table-only.
struct LawValues {
  double delta_deg;      // rotation about the expected axis
  Eigen::Vector3d axis;  // unit rotation axis (object frame)
  double trans_mm;
  double pk1, pk2, pk4;
};
LawValues law_values(const Protocol& protocol, double theta_deg,
                     double alpha_deg, double distance_mm);

// Draws one push's outcome. `variation` scales the push-to-push variation
// (1 = the default realism, 0 = the laws exactly).
PushOutcome draw_push_outcome(const Protocol& protocol, const PlannedPush& push,
                              double variation, std::mt19937_64& rng);

// Minimum-jerk profile 10t^3 - 15t^4 + 6t^5 on [0, 1], clamped outside: the
// polynomial motion planner of section 4.3.
double minimum_jerk(double tau);

}  // namespace pushlab
