#include "pushlab/rewards/subgrid_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <vector>

namespace pushlab {
namespace {

// Which of the six terms a model has: 1, u, v, u^2, uv, v^2.
using Terms = std::array<bool, 6>;
constexpr Terms kFull{true, true, true, true, true, true};
constexpr Terms kNoCross{true, true, true, true, false, true};
constexpr Terms kUOnly{true, true, false, true, false, false};
constexpr Terms kVOnly{true, false, true, false, false, true};

struct Sample {
  double u, v, z;
};

// Least-squares coefficients of the model's terms (zero for absent terms);
// false when the samples do not determine them.
bool fit(const std::vector<Sample>& s, const Terms& terms,
         std::array<double, 6>& c) {
  const int k = static_cast<int>(std::count(terms.begin(), terms.end(), true));
  if (static_cast<int>(s.size()) < k) return false;
  Eigen::MatrixXd a(s.size(), k);
  Eigen::VectorXd b(s.size());
  for (size_t r = 0; r < s.size(); ++r) {
    const double all[6] = {
        1, s[r].u, s[r].v, s[r].u * s[r].u, s[r].u * s[r].v, s[r].v * s[r].v};
    int col = 0;
    for (int t = 0; t < 6; ++t) {
      if (terms[t]) a(r, col++) = all[t];
    }
    b(r) = s[r].z;
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  if (qr.rank() < k) return false;
  const Eigen::VectorXd x = qr.solve(b);
  int col = 0;
  for (int t = 0; t < 6; ++t) c[t] = terms[t] ? x(col++) : 0.0;
  return true;
}

double eval(const std::array<double, 6>& c, double u, double v) {
  return c[0] + c[1] * u + c[2] * v + c[3] * u * u + c[4] * u * v +
         c[5] * v * v;
}

// Maximum of a + b t + q t^2 over [lo, hi].
double argmax_1d(double b, double q, double lo, double hi) {
  auto f = [&](double t) { return b * t + q * t * t; };
  double best = f(lo) >= f(hi) ? lo : hi;
  if (q < 0) {
    const double t = -b / (2 * q);
    if (t > lo && t < hi && f(t) > f(best)) best = t;
  }
  return best;
}

// Maximum of the quadratic over the box: the concave vertex when inside,
// else the best point of the four edges.
std::pair<double, double> argmax_box(const std::array<double, 6>& c, double u0,
                                     double u1, double v0, double v1) {
  std::vector<std::pair<double, double>> candidates;
  const double det = 4 * c[3] * c[5] - c[4] * c[4];
  if (c[3] < 0 && det > 0) {
    // Gradient zero: [2c3 c4; c4 2c5] [u v]' = -[c1 c2]'.
    const double u = (-2 * c[5] * c[1] + c[4] * c[2]) / det;
    const double v = (-2 * c[3] * c[2] + c[4] * c[1]) / det;
    if (u >= u0 && u <= u1 && v >= v0 && v <= v1) return {u, v};
  }
  // Edges at fixed v: q(u) = ... + (c1 + c4 v) u + c3 u^2; likewise in v.
  for (double v : {v0, v1}) {
    candidates.push_back({argmax_1d(c[1] + c[4] * v, c[3], u0, u1), v});
  }
  for (double u : {u0, u1}) {
    candidates.push_back({u, argmax_1d(c[2] + c[4] * u, c[5], v0, v1)});
  }
  auto best = candidates.front();
  for (const auto& p : candidates) {
    if (eval(c, p.first, p.second) > eval(c, best.first, best.second)) best = p;
  }
  return best;
}

}  // namespace

SubgridOptimum subgrid_optimum(const GridValues& g, size_t i, size_t j) {
  SubgridOptimum out;
  out.x = g.x.at(i);
  out.y = g.y.at(j);
  out.value = g.at(i, j);
  out.cells = 1;
  // Local coordinates in lattice steps, so both axes are equally well
  // conditioned whatever their units and spacing.
  const double hx = i + 1 < g.x.size() ? g.x[i + 1] - g.x[i]
                    : i > 0            ? g.x[i] - g.x[i - 1]
                                       : 1.0;
  const double hy = j + 1 < g.y.size() ? g.y[j + 1] - g.y[j]
                    : j > 0            ? g.y[j] - g.y[j - 1]
                                       : 1.0;
  std::vector<Sample> all, along_u, along_v;
  std::set<double> us, vs;
  for (int di = -1; di <= 1; ++di) {
    for (int dj = -1; dj <= 1; ++dj) {
      const size_t ni = i + di, nj = j + dj;
      if (!g.has(ni, nj)) continue;
      const Sample s{(g.x[ni] - out.x) / hx, (g.y[nj] - out.y) / hy,
                     g.at(ni, nj)};
      all.push_back(s);
      us.insert(s.u);
      vs.insert(s.v);
      if (dj == 0) along_u.push_back(s);
      if (di == 0) along_v.push_back(s);
    }
  }
  std::array<double, 6> c{};
  const std::vector<Sample>* used = nullptr;
  if (us.size() >= 3 && vs.size() >= 3) {
    if (fit(all, kFull, c)) {
      out.model = "full";
      used = &all;
    } else if (fit(all, kNoCross, c)) {
      out.model = "no_cross";
      used = &all;
    }
  }
  // A parabola along one axis where the other has fewer than 3 values.
  if (!used && along_u.size() >= 3 && fit(along_u, kUOnly, c)) {
    out.model = "x_only";
    used = &along_u;
  }
  if (!used && along_v.size() >= 3 && fit(along_v, kVOnly, c)) {
    out.model = "y_only";
    used = &along_v;
  }
  if (!used) return out;
  double u0 = 0, u1 = 0, v0 = 0, v1 = 0;
  for (const Sample& s : *used) {
    u0 = std::min(u0, s.u);
    u1 = std::max(u1, s.u);
    v0 = std::min(v0, s.v);
    v1 = std::max(v1, s.v);
  }
  const auto [u, v] = argmax_box(c, u0, u1, v0, v1);
  out.x += u * hx;
  out.y += v * hy;
  out.value = eval(c, u, v);
  out.cells = static_cast<int>(used->size());
  return out;
}

}  // namespace pushlab
