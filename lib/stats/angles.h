#pragma once

#include <numbers>

namespace pushlab {

// The one place for degree/radian conversion: x_deg * kRadPerDeg is in
// radians, x_rad * kDegPerRad in degrees.
inline constexpr double kRadPerDeg = std::numbers::pi / 180;
inline constexpr double kDegPerRad = 180 / std::numbers::pi;

}  // namespace pushlab
