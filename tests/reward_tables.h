#pragma once

// Hand-made reward tables shared by the tests of lib/rewards and of
// pushlab reward-map.

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace pushlab::test {

// A standard normal draw by Box-Muller from the top 53 bits of two draws,
// the same on every platform.
inline double normal(std::mt19937_64& rng) {
  const double u1 = (static_cast<double>(rng() >> 11) + 0.5) * 0x1p-53;
  const double u2 = static_cast<double>(rng() >> 11) * 0x1p-53;
  return std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
}

struct ParaboloidPush {
  double theta_deg, alpha_deg, vz;
};

// The true optimum of paraboloid_pushes.
constexpr double kParaboloidTheta = 4, kParaboloidAlpha = -5;

// The concave paraboloid V_z = 0.1 - 0.05 (u^2 + v^2 - 0.3 u v), u =
// (theta - 4) / 40, v = (alpha + 5) / 40, with its vertex at (4, -5); on a
// 5 x 5 grid (-30..30 by 15) the best cell is (0, 0) and the vertex lies
// inside its 3 x 3 neighbourhood, where the sub-grid quadratic is exact.
// `repeats` pushes per cell with noise of sd 0.002.
inline std::vector<ParaboloidPush> paraboloid_pushes(int repeats,
                                                     std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<ParaboloidPush> pushes;
  for (int t = -30; t <= 30; t += 15) {
    for (int a = -30; a <= 30; a += 15) {
      const double u = (t - kParaboloidTheta) / 40.0,
                   v = (a - kParaboloidAlpha) / 40.0;
      const double f = 0.1 - 0.05 * (u * u + v * v - 0.3 * u * v);
      for (int r = 0; r < repeats; ++r)
        pushes.push_back({double(t), double(a), f + 0.002 * normal(rng)});
    }
  }
  return pushes;
}

}  // namespace pushlab::test
