#pragma once

// Options that take a 3-vector ("a,b,c": --axis, --pk-ref, --pk-weights).

#include <optional>
#include <string>

#include "pushlab/rewards/reward_settings.h"

namespace pushlab {

// "a,b,c": three finite numbers; empty text: not given. Throws UsageError
// naming `option`.
std::optional<Vec3> parse_vec3(const std::string& text,
                               const std::string& option);

}  // namespace pushlab
