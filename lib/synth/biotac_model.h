#pragma once

#include <vector>

namespace pushlab {

// Monotone piecewise-cubic (Fritsch-Carlson) interpolation: smooth, and it
// never overshoots its knots, so a PDC curve has no spurious bumps.
class Pchip {
 public:
  Pchip() = default;
  Pchip(std::vector<double> x, std::vector<double> y);
  double operator()(double x) const;  // clamped to the end values outside

 private:
  std::vector<double> x_, y_, slope_;
};

struct PushOutcome;

// The zeroed push-finger PDC of one action pair against the normalised push
// time u = (t - t0) / duration_scale, u in [-1, 7] (Fig. 4.10): zero before
// contact, rises at pk1 to u = 1.7, reaches the second-phase value at 3.5,
// falls back to the residual pk4 at 7. Outside [−1, 7] the end values hold.
Pchip push_finger_curve(const PushOutcome& outcome);

}  // namespace pushlab
