#include "pushlab/rewards/reward_settings.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <vector>

#include "pushlab/io/input_error.h"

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
    throw SettingError::of(
        "manipulation",
        fmt::format("expected yaw or pitch, got '{}'", manipulation));
  }
  return s;
}

RewardSettings resolve_reward_settings(const RewardOverrides& given) {
  RewardSettings s;
  if (!given.manipulation.empty()) {
    s = thesis_reward_settings(given.manipulation);
  } else {
    std::vector<std::string> fields = {"manipulation"};
    if (!given.pk_ref) fields.push_back("pk_ref");
    if (!given.pk_weights) fields.push_back("pk_weights");
    if (!given.axis) fields.push_back("axis");
    if (!given.w_h) fields.push_back("w_h");
    if (!given.w_v) fields.push_back("w_v");
    if (fields.size() > 1) {
      std::vector<std::string> missing;
      for (size_t i = 1; i < fields.size(); ++i)
        missing.push_back(fmt::format("{{{}}}", i));
      throw SettingError(
          fields, fmt::format("no {{0}} yaw|pitch to take the thesis settings "
                              "from, and {} not given",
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
      throw SettingError::of(
          "pk_weights",
          fmt::format("every weight must be a finite number > 0, got {}",
                      fmt::join(s.pk_weights, ",")));
    }
  }
  const double norm = std::sqrt(s.axis[0] * s.axis[0] + s.axis[1] * s.axis[1] +
                                s.axis[2] * s.axis[2]);
  if (!(norm > 0) || !std::isfinite(norm)) {
    throw SettingError::of("axis",
                           fmt::format("expected a non-zero vector, got {}",
                                       fmt::join(s.axis, ",")));
  }
  for (double& a : s.axis) a /= norm;
  for (double v : {s.w_h, s.w_v}) {
    if (!std::isfinite(v))
      throw SettingError({"w_h", "w_v"}, "{0}/{1}: expected finite numbers");
  }
  for (double v : s.pk_ref) {
    if (!std::isfinite(v))
      throw SettingError::of("pk_ref", "expected finite numbers");
  }
  return s;
}

}  // namespace pushlab
