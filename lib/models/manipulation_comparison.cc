#include "pushlab/models/manipulation_comparison.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "pushlab/stats/student_t.h"
#include "pushlab/stats/summary.h"

namespace pushlab {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

FitParameter mean_parameter(const std::string& name,
                            const std::vector<double>& values, long& n,
                            double& sd) {
  const Summary s = summarize(values);
  FitParameter p;
  p.name = name;
  n = s.n;
  p.value = s.mean ? *s.mean : kNan;
  p.se = p.ci_low = p.ci_high = sd = kNan;
  if (s.sd) {
    sd = *s.sd;
    p.se = *s.sd / std::sqrt(static_cast<double>(s.n));
    const double t = student_t_quantile(0.975, static_cast<double>(s.n - 1));
    p.ci_low = p.value - t * p.se;
    p.ci_high = p.value + t * p.se;
  }
  return p;
}

}  // namespace

ManipulationComparison compare_manipulation(
    const std::vector<double>& delta_deg, const std::vector<double>& trans_mm,
    const std::vector<std::string>& sequence) {
  ManipulationComparison out;
  for (size_t i = 0; i < delta_deg.size(); ++i) {
    if (std::isnan(delta_deg[i])) {
      ++out.left_out;
      continue;
    }
    const std::string seq = sequence.empty() ? "" : sequence[i];
    auto it = std::find_if(
        out.manipulations.begin(), out.manipulations.end(),
        [&](const ManipulationMaximum& m) { return m.sequence == seq; });
    const double rotation = std::fabs(delta_deg[i]);
    // The first push reaching the largest rotation wins ties.
    if (it == out.manipulations.end()) {
      ManipulationMaximum m;
      m.sequence = seq;
      m.push_index = static_cast<long>(i);
      m.max_rotation_deg = rotation;
      out.manipulations.push_back(m);
      it = out.manipulations.end() - 1;
    } else if (rotation > it->max_rotation_deg) {
      it->push_index = static_cast<long>(i);
      it->max_rotation_deg = rotation;
    }
  }
  if (out.manipulations.empty())
    throw std::invalid_argument("no push has a value for delta_deg");
  std::vector<double> rotations, errors, per_deg;
  for (ManipulationMaximum& m : out.manipulations) {
    const double t = trans_mm[static_cast<size_t>(m.push_index)];
    rotations.push_back(m.max_rotation_deg);
    if (std::isnan(t)) continue;  // no position error at the maximum
    m.position_error_mm = t;
    errors.push_back(t);
    if (m.max_rotation_deg > 0) {
      m.mm_per_deg = t / m.max_rotation_deg;
      per_deg.push_back(*m.mm_per_deg);
    }
  }
  out.n.resize(3);
  out.sd.resize(3);
  out.params.push_back(
      mean_parameter("max_rotation_deg", rotations, out.n[0], out.sd[0]));
  out.params.push_back(
      mean_parameter("position_error_mm", errors, out.n[1], out.sd[1]));
  out.params.push_back(
      mean_parameter("mm_per_deg", per_deg, out.n[2], out.sd[2]));
  return out;
}

}  // namespace pushlab
