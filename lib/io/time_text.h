#pragma once

#include <string>

namespace pushlab {

// A time or duration in seconds for a message: fixed point to the microsecond,
// trailing zeros dropped ("1581072654.2146", "60.01", "-3"). Times since 1970
// (ROS clocks, ~1.6e9 s) keep their fractions, which "%g" rounds away.
std::string seconds_text(double seconds);

}  // namespace pushlab
