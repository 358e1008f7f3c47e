#pragma once

// The reward settings' options (--manipulation, --pk-ref, --pk-weights,
// --axis, --wh, --wv) of reward-map, suggest and explore: one spelling, one
// resolution to RewardSettings (docs/methods.md 2).

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "pushlab/rewards/reward_settings.h"

namespace pushlab {

struct RewardOptions {
  std::string manipulation;
  std::string pk_ref, pk_weights, axis;
  std::optional<double> w_h, w_v;
};

// Adds the options; `with_axis` false leaves out --axis (explore: the
// simulator's visual network has its own V_r').
void add_reward_options(CLI::App& sub, RewardOptions& options,
                        bool with_axis = true);

// What the options give; anything not given comes from the thesis
// settings of the manipulation (resolve_reward_settings). `defaults_only`:
// whether nothing but --manipulation was given.
RewardSettings resolve_reward_options(const RewardOptions& options,
                                      bool* defaults_only = nullptr);

// "pitch thesis settings: pK' = [...], w = [...], V_r' = [...], w_H = .., w_V
// = ..", for titles and stdout.
std::string reward_settings_text(const RewardSettings& settings,
                                 bool defaults_only);
// {"manipulation", "pk_ref", "pk_weights", "axis", "w_h", "w_v"}.
nlohmann::json reward_settings_json(const RewardSettings& settings);
// The same keys into provenance options.
void set_reward_provenance(class Provenance& provenance,
                           const RewardSettings& settings);

}  // namespace pushlab
