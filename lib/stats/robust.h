#pragma once

#include <optional>
#include <vector>

namespace pushlab {

// 1.4826 x MAD estimates the sd of normally distributed values and ignores
// the few large ones (a disturbance, a slip) that would inflate an sd.
inline constexpr double kMadToSd = 1.4826;

// The median (the mean of the two middle values for an even count); none
// for no values.
std::optional<double> median(std::vector<double> values);
// kMadToSd x the median absolute deviation from the median; none for no
// values.
std::optional<double> robust_sd(const std::vector<double>& values);

}  // namespace pushlab
