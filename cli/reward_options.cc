#include "reward_options.h"

#include <fmt/format.h>

#include "pushlab/io/provenance.h"
#include "vector_option.h"

namespace pushlab {

void add_reward_options(CLI::App& sub, RewardOptions& o, bool with_axis) {
  sub.add_option("--manipulation", o.manipulation,
                 "yaw or pitch: the thesis settings (docs/methods.md 2) for "
                 "anything not given")
      ->check(CLI::IsMember({"yaw", "pitch"}));
  sub.add_option("--pk-ref", o.pk_ref,
                 "Expected haptic feature pK' = pk1,pk2,pk4");
  sub.add_option("--pk-weights", o.pk_weights,
                 "Weights w of the standardised distance, all > 0");
  if (with_axis) {
    sub.add_option("--axis", o.axis,
                   "Expected rotation axis V_r' = x,y,z (normalised)");
  }
  sub.add_option("--wh", o.w_h, "Weight of R_H in R_total");
  sub.add_option("--wv", o.w_v, "Weight of R_V in R_total");
}

RewardSettings resolve_reward_options(const RewardOptions& o,
                                      bool* defaults_only) {
  RewardOverrides given;
  given.manipulation = o.manipulation;
  given.pk_ref = parse_vec3(o.pk_ref, "--pk-ref");
  given.pk_weights = parse_vec3(o.pk_weights, "--pk-weights");
  given.axis = parse_vec3(o.axis, "--axis");
  given.w_h = o.w_h;
  given.w_v = o.w_v;
  if (defaults_only) {
    *defaults_only = !given.pk_ref && !given.pk_weights && !given.axis &&
                     !given.w_h && !given.w_v;
  }
  return resolve_reward_settings(given);
}

std::string reward_settings_text(const RewardSettings& settings,
                                 bool defaults_only) {
  const std::string source =
      settings.manipulation.empty()
          ? "settings"
          : fmt::format("{} {}", settings.manipulation,
                        defaults_only ? "thesis settings" : "settings");
  return fmt::format(
      "{}: pK' = [{:g}, {:g}, {:g}], w = [{:g}, {:g}, {:g}], V_r' = [{:.3g}, "
      "{:.3g}, {:.3g}], w_H = {:g}, w_V = {:g}",
      source, settings.pk_ref[0], settings.pk_ref[1], settings.pk_ref[2],
      settings.pk_weights[0],
      // + 0.0: a normalised -0 axis component prints as 0.
      settings.pk_weights[1], settings.pk_weights[2], settings.axis[0] + 0.0,
      settings.axis[1] + 0.0, settings.axis[2] + 0.0, settings.w_h,
      settings.w_v);
}

nlohmann::json reward_settings_json(const RewardSettings& s) {
  auto vec = [](const Vec3& v) { return nlohmann::json{v[0], v[1], v[2]}; };
  return {{"manipulation", s.manipulation},
          {"pk_ref", vec(s.pk_ref)},
          {"pk_weights", vec(s.pk_weights)},
          {"axis", vec(s.axis)},
          {"w_h", s.w_h},
          {"w_v", s.w_v}};
}

void set_reward_provenance(Provenance& provenance,
                           const RewardSettings& settings) {
  provenance.set_option("manipulation", settings.manipulation);
  provenance.set_option("pk_ref", settings.pk_ref);
  provenance.set_option("pk_weights", settings.pk_weights);
  provenance.set_option("axis", settings.axis);
  provenance.set_option("w_h", settings.w_h);
  provenance.set_option("w_v", settings.w_v);
}

}  // namespace pushlab
