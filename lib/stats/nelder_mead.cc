#include "pushlab/stats/nelder_mead.h"

#include <algorithm>
#include <numeric>
#include <vector>

namespace pushlab {

NelderMeadResult nelder_mead(
    const std::function<double(const Eigen::VectorXd&)>& f,
    const Eigen::VectorXd& start, const Eigen::VectorXd& lower,
    const Eigen::VectorXd& upper, double step, int max_evaluations,
    double tolerance) {
  const Eigen::Index d = start.size();
  int evaluations = 0;
  auto clamp = [&](Eigen::VectorXd x) {
    return Eigen::VectorXd(x.cwiseMax(lower).cwiseMin(upper));
  };
  auto eval = [&](const Eigen::VectorXd& x) {
    ++evaluations;
    return f(x);
  };
  std::vector<Eigen::VectorXd> points{clamp(start)};
  for (Eigen::Index i = 0; i < d; ++i) {
    Eigen::VectorXd p = points[0];
    // Step inward where the start sits on its upper bound.
    p[i] += p[i] + step <= upper[i] ? step : -step;
    points.push_back(clamp(p));
  }
  std::vector<double> values;
  for (const Eigen::VectorXd& p : points) values.push_back(eval(p));
  std::vector<size_t> order(points.size());
  while (evaluations < max_evaluations) {
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return values[a] < values[b]; });
    const size_t best = order.front(), worst = order.back();
    const size_t second = order[order.size() - 2];
    if (values[worst] - values[best] < tolerance) break;
    Eigen::VectorXd centroid = Eigen::VectorXd::Zero(d);
    for (size_t i : order)
      if (i != worst) centroid += points[i];
    centroid /= static_cast<double>(d);
    const Eigen::VectorXd reflected =
        clamp(centroid + (centroid - points[worst]));
    const double f_reflected = eval(reflected);
    if (f_reflected < values[best]) {
      const Eigen::VectorXd expanded =
          clamp(centroid + 2 * (centroid - points[worst]));
      const double f_expanded = eval(expanded);
      const bool expand = f_expanded < f_reflected;
      points[worst] = expand ? expanded : reflected;
      values[worst] = expand ? f_expanded : f_reflected;
    } else if (f_reflected < values[second]) {
      points[worst] = reflected;
      values[worst] = f_reflected;
    } else {
      const Eigen::VectorXd contracted =
          clamp(centroid + 0.5 * (points[worst] - centroid));
      const double f_contracted = eval(contracted);
      if (f_contracted < values[worst]) {
        points[worst] = contracted;
        values[worst] = f_contracted;
      } else {
        for (size_t i : order) {
          if (i == best) continue;
          points[i] = clamp(points[best] + 0.5 * (points[i] - points[best]));
          values[i] = eval(points[i]);
        }
      }
    }
  }
  const size_t best = static_cast<size_t>(
      std::min_element(values.begin(), values.end()) - values.begin());
  return {points[best], values[best], evaluations};
}

}  // namespace pushlab
