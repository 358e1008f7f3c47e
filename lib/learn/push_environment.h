#pragma once

#include <Eigen/Core>
#include <array>

#include "pushlab/learn/simulator.h"

namespace pushlab {

// The episode of section 5.4.1 (Eq. 5.36) on the simulator.
struct EpisodeSettings {
  int horizon = 12;          // H
  double gamma = 0.8;        // discount
  double step_mm = 1;        // fingertip move per action
  double k_visual = 1;       // k = [k_visual, k_haptic]
  double k_haptic = 0;       // visual-only 0, visual-haptic 0.01
  double final_weight = 10;  // r_end = 10 r_V(x_H)
  double start_sd_mm = 0.1;  // x_0 ~ N(0, sd^2 I): "randomly around (0,0,0)"
  // r_stepH: R_H of Eq. 4.2 (docs/methods.md 2, the default), or the push force
  // pk1 itself (the reading of the thesis's footnote 9, "efficiently refers
  // to the large push force"), offered for comparison.
  bool haptic_force = false;
};
constexpr int kMaxHorizon = 64;

// The two step rewards at a fingertip displacement.
struct StepReward {
  double r_v = 0;  // the visual network's R_V (rad)
  double r_h = 0;  // R_H (Eq. 4.2) of the pk1, pk2 networks (or pk1); 0
                   // unless used
};

// State: the push fingertip's displacement x (mm, push frame); action: a
// push direction u = (theta, alpha) in rad; a step moves x by step_mm
// along u. The simulator is queried at the push command equivalent to x:
// P_l = |x| and (theta, alpha) from x = P_l (cos a cos t, cos a sin t, sin a).
class PushEnvironment {
 public:
  PushEnvironment(const Simulator& simulator, const EpisodeSettings& settings);

  const EpisodeSettings& settings() const { return settings_; }
  const Simulator& simulator() const { return *simulator_; }
  bool uses_haptic() const { return settings_.k_haptic != 0; }

  // (theta_deg, alpha_deg, P_l mm) of a displacement; theta = alpha = 0 at
  // x = 0.
  static Eigen::Vector3d push_command(const Eigen::Vector3d& x);
  // Unit vector of a push direction (theta, alpha) in rad.
  static Eigen::Vector3d direction(const Eigen::Vector2d& u);

  // R_V and (when k_haptic != 0) R_H at x. R_H leaves pk4 at its expected
  // value pK'_3: the thesis does not use the pk4 network for learning.
  StepReward step_reward(const Eigen::Vector3d& x) const;
  // Weight of the reward received on reaching x_j (j = 1..H): gamma^(H-j)
  // for j < H (Eq. 5.36's sum), and final_weight on R_V alone at j = H.
  double weight(int j) const { return weights_[j]; }
  // The episode reward's two parts for a reward at x_j: (reward, visual part).
  std::array<double, 2> reward_at(int j, const Eigen::Vector3d& x) const;

 private:
  const Simulator* simulator_;
  EpisodeSettings settings_;
  std::array<double, kMaxHorizon + 1> weights_{};
};

}  // namespace pushlab
