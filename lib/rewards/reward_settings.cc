#include "rewards/reward_settings.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <vector>

#include "io/input_error.h"

namespace pushlab {

RewardSettings thesis_reward_settings(const std::string& manipulation) {
  RewardSettings s;
  s.manipulation = manipulation;
  if (manipulation == "pitch") {
    // Fig. 4.18(c), Eq. 4.4 with Fig. 4.21's weights.
    s.pk_ref = {40, -20, 0};
    s.pk_weights = {40, 20, 10};
    s.axis = {0, -1, 0};
    s.w_h = 1;
    s.w_v = 0.5;
  } else if (manipulation == "yaw") {
    // Fig. 4.23(a), Fig. 4.26's weights.
    s.pk_ref = {20, 10, 0};
    s.pk_weights = {20, 20, 10};
    s.axis = {0, 0, -1};
    s.w_h = 1;
    s.w_v = 20;
  } else {
    throw UsageError(fmt::format(
        "--manipulation: expected yaw or pitch, got '{}'", manipulation));
  }
  return s;
}

RewardSettings resolve_reward_settings(const RewardOverrides& given) {
  RewardSettings s;
  if (!given.manipulation.empty()) {
    s = thesis_reward_settings(given.manipulation);
  } else {
    std::vector<std::string> missing;
    if (!given.pk_ref) missing.push_back("--pk-ref");
    if (!given.pk_weights) missing.push_back("--pk-weights");
    if (!given.axis) missing.push_back("--axis");
    if (!given.w_h) missing.push_back("--wh");
    if (!given.w_v) missing.push_back("--wv");
    if (!missing.empty()) {
      throw UsageError(fmt::format(
          "no --manipulation yaw|pitch to take the thesis settings from, and "
          "{} not given",
          fmt::join(missing, ", ")));
    }
  }
  if (given.pk_ref) s.pk_ref = *given.pk_ref;
  if (given.pk_weights) s.pk_weights = *given.pk_weights;
  if (given.axis) s.axis = *given.axis;
  if (given.w_h) s.w_h = *given.w_h;
  if (given.w_v) s.w_v = *given.w_v;
  for (double w : s.pk_weights) {
    if (!(w > 0) || !std::isfinite(w)) {
      throw UsageError(fmt::format(
          "--pk-weights: every weight must be a finite number > 0, got {}",
          fmt::join(s.pk_weights, ",")));
    }
  }
  const double norm = std::sqrt(s.axis[0] * s.axis[0] + s.axis[1] * s.axis[1] +
                                s.axis[2] * s.axis[2]);
  if (!(norm > 0) || !std::isfinite(norm)) {
    throw UsageError(fmt::format("--axis: expected a non-zero vector, got {}",
                                 fmt::join(s.axis, ",")));
  }
  for (double& a : s.axis) a /= norm;
  for (double v : {s.w_h, s.w_v}) {
    if (!std::isfinite(v))
      throw UsageError("--wh/--wv: expected finite numbers");
  }
  for (double v : s.pk_ref) {
    if (!std::isfinite(v))
      throw UsageError("--pk-ref: expected finite numbers");
  }
  return s;
}

}  // namespace pushlab
