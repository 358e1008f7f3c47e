#include "pushlab/synth/biotac_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "pushlab/synth/motion_model.h"

namespace pushlab {

Pchip::Pchip(std::vector<double> x, std::vector<double> y)
    : x_(std::move(x)), y_(std::move(y)) {
  const size_t n = x_.size();
  if (n < 2 || y_.size() != n) throw std::invalid_argument("Pchip: bad knots");
  std::vector<double> h(n - 1), d(n - 1);
  for (size_t i = 0; i + 1 < n; ++i) {
    h[i] = x_[i + 1] - x_[i];
    d[i] = (y_[i + 1] - y_[i]) / h[i];
  }
  slope_.assign(n, 0.0);
  slope_[0] = d[0];
  slope_[n - 1] = d[n - 2];
  for (size_t i = 1; i + 1 < n; ++i) {
    if (d[i - 1] * d[i] <= 0) {
      slope_[i] = 0;  // a local extremum stays at the knot
    } else {
      const double w1 = 2 * h[i] + h[i - 1], w2 = h[i] + 2 * h[i - 1];
      slope_[i] = (w1 + w2) / (w1 / d[i - 1] + w2 / d[i]);
    }
  }
}

double Pchip::operator()(double x) const {
  if (x <= x_.front()) return y_.front();
  if (x >= x_.back()) return y_.back();
  const size_t i = std::upper_bound(x_.begin(), x_.end(), x) - x_.begin() - 1;
  const double h = x_[i + 1] - x_[i];
  const double t = (x - x_[i]) / h;
  const double t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * y_[i] + (t3 - 2 * t2 + t) * h * slope_[i] +
         (-2 * t3 + 3 * t2) * y_[i + 1] + (t3 - t2) * h * slope_[i + 1];
}

Pchip push_finger_curve(const PushOutcome& o) {
  const double a = 1.7 * o.pk1;      // p(1.7)
  const double b = a + 1.8 * o.pk2;  // p(3.5)
  const double e_fraction = 0.05;    // what is left at the end of the move back
  // The move back starts at u = 3 with the minimum-jerk planner; by u = 3.5 it
  // has covered minimum_jerk(1/6) of its way from the peak c to e.
  const double m = minimum_jerk(0.5 / 3.0);
  // b = c - m (c - e), e = pk4 + e_fraction (c - pk4)  =>  solve for c.
  const double k = 1.0 - m + m * e_fraction;
  const double c = (b - m * (1.0 - e_fraction) * o.pk4) / k;
  const double e = o.pk4 + e_fraction * (c - o.pk4);
  std::vector<double> u{-1.0, 0.0, 1.7};
  std::vector<double> y{0.0, 0.0, a};
  if (o.valley > 0) {
    u.push_back(2.4);
    y.push_back(std::min(a, c) - o.valley);
  }
  for (auto [ui, yi] :
       {std::pair{3.0, c}, {3.5, b}, {6.0, e}, {7.0, o.pk4}, {7.5, o.pk4}}) {
    u.push_back(ui);
    y.push_back(yi);
  }
  return Pchip(u, y);
}

}  // namespace pushlab
