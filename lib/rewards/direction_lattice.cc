#include "pushlab/rewards/direction_lattice.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <set>

#include "pushlab/io/input_error.h"

namespace pushlab {
namespace {

constexpr double kTolerance = 1e-9;
constexpr long kMaxAxisValues = 1000;
const char* const kAxisColumns[] = {"theta_deg", "alpha_deg", "distance_mm"};

double axis_value(const PushRow& row, int axis) {
  return axis == 0   ? row.theta_deg
         : axis == 1 ? row.alpha_deg
                     : row.distance_mm;
}

std::optional<size_t> find_value(const std::vector<double>& values, double v) {
  for (size_t i = 0; i < values.size(); ++i) {
    if (std::fabs(values[i] - v) <= kTolerance * std::max(1.0, std::fabs(v)))
      return i;
  }
  return std::nullopt;
}

}  // namespace

std::vector<double> LatticeAxis::values() const {
  if (!(step > 0)) return {lo};
  const long n = std::lround((hi - lo) / step);
  std::vector<double> v;
  // lo + k step, not repeated additions: no drift over the axis.
  for (long k = 0; k <= n; ++k) v.push_back(lo + static_cast<double>(k) * step);
  return v;
}

void check_lattice_axis(const LatticeAxis& axis, const std::string& field) {
  if (!std::isfinite(axis.lo) || !std::isfinite(axis.hi) ||
      !std::isfinite(axis.step) || axis.lo > axis.hi || axis.step < 0) {
    throw SettingError::of(
        field, fmt::format("got {:g},{:g},{:g}: expected MIN,MAX,STEP with "
                           "MIN <= MAX and STEP >= 0",
                           axis.lo, axis.hi, axis.step));
  }
  if (axis.lo == axis.hi) return;
  if (!(axis.step > 0)) {
    throw SettingError::of(
        field,
        fmt::format("range {:g} to {:g} needs a step > 0", axis.lo, axis.hi));
  }
  const double cells = (axis.hi - axis.lo) / axis.step;
  if (cells > kMaxAxisValues ||
      std::fabs(cells - std::round(cells)) > 1e-6 * std::max(1.0, cells)) {
    throw SettingError::of(
        field,
        fmt::format("range {:g} to {:g} is not a whole number of steps of "
                    "{:g} (at most {})",
                    axis.lo, axis.hi, axis.step, kMaxAxisValues));
  }
}

Eigen::Vector3d DirectionLattice::command(size_t cell) const {
  const auto p = position(cell);
  return {thetas[p[0]], alphas[p[1]], distances[p[2]]};
}

std::array<size_t, 3> DirectionLattice::position(size_t cell) const {
  const size_t alpha = cell % alphas.size();
  const size_t rest = cell / alphas.size();
  return {rest % thetas.size(), alpha, rest / thetas.size()};
}

std::optional<size_t> DirectionLattice::find(double theta_deg, double alpha_deg,
                                             double distance_mm) const {
  const auto t = find_value(thetas, theta_deg);
  const auto a = find_value(alphas, alpha_deg);
  const auto d = find_value(distances, distance_mm);
  if (!t || !a || !d) return std::nullopt;
  return index(*t, *a, *d);
}

long DirectionLattice::cell_distance(size_t a, size_t b) const {
  const auto pa = position(a), pb = position(b);
  long d = 0;
  for (int k = 0; k < 3; ++k) {
    d = std::max(
        d, std::labs(static_cast<long>(pa[k]) - static_cast<long>(pb[k])));
  }
  return d;
}

DirectionLattice make_lattice(const LatticeAxis& theta,
                              const LatticeAxis& alpha,
                              const LatticeAxis& distance) {
  return {theta.values(), alpha.values(), distance.values()};
}

LatticeAxis axis_of_pushes(const std::vector<PushRow>& rows, int axis,
                           const std::string& file) {
  std::set<double> distinct;
  for (const PushRow& r : rows) distinct.insert(axis_value(r, axis));
  const std::vector<double> v(distinct.begin(), distinct.end());
  LatticeAxis a{v.front(), v.back(), 0};
  if (v.size() < 2) return a;
  a.step = INFINITY;
  for (size_t i = 1; i < v.size(); ++i)
    a.step = std::min(a.step, v[i] - v[i - 1]);
  for (double x : v) {
    const double k = (x - a.lo) / a.step;
    if (std::fabs(k - std::round(k)) > 1e-6 ||
        (a.hi - a.lo) / a.step > kMaxAxisValues) {
      throw_in_file(
          file, fmt::format("{} values {:g} .. {:g} are not on one step (the "
                            "smallest difference is {:g}, and {:g} is off it): "
                            "give the hand's limits as MIN,MAX,STEP",
                            kAxisColumns[axis], a.lo, a.hi, a.step, x));
    }
  }
  return a;
}

}  // namespace pushlab
