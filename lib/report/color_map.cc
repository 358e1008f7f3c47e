// The colour maps of plot.h.

#include <algorithm>
#include <cmath>

#include "pushlab/report/plot.h"

namespace pushlab {

Color ColorMap::at(double t) const {
  if (stops.empty()) return {};
  if (!(t > 0)) return stops.front();  // also NaN
  if (t >= 1) return stops.back();
  const double pos = t * static_cast<double>(stops.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  const double f = pos - static_cast<double>(i);
  const Color& a = stops[i];
  const Color& b = stops[std::min(i + 1, stops.size() - 1)];
  auto mix = [f](int u, int v) {
    return static_cast<int>(std::lround(u + f * (v - u)));
  };
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b),
          a.alpha + f * (b.alpha - a.alpha)};
}

ColorMap viridis() {
  // matplotlib's viridis at 9 evenly spaced points.
  return {{{68, 1, 84},
           {71, 44, 122},
           {59, 81, 139},
           {44, 113, 142},
           {33, 144, 141},
           {39, 173, 129},
           {92, 200, 99},
           {170, 220, 50},
           {253, 231, 37}}};
}

ColorMap blue_white_red() {
  // ColorBrewer RdBu, reversed so that negative is blue.
  return {{{33, 102, 172},
           {103, 169, 207},
           {209, 229, 240},
           {247, 247, 247},
           {253, 219, 199},
           {239, 138, 98},
           {178, 24, 43}}};
}

}  // namespace pushlab
