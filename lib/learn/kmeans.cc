#include "pushlab/learn/kmeans.h"

#include <limits>
#include <stdexcept>

#include "pushlab/stats/rng.h"

namespace pushlab {
namespace {

// Index of the nearest centre (the lower index on a tie) and its squared
// distance.
std::pair<int, double> nearest(const Eigen::MatrixXd& centres,
                               const Eigen::MatrixXd& points, Eigen::Index i) {
  int best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (Eigen::Index c = 0; c < centres.rows(); ++c) {
    const double d = (centres.row(c) - points.row(i)).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(c);
    }
  }
  return {best, best_d};
}

}  // namespace

KMeansResult kmeans(const Eigen::MatrixXd& points, int k, uint64_t seed,
                    int max_iterations) {
  const Eigen::Index n = points.rows();
  if (k < 1 || k > n) {
    throw std::invalid_argument("kmeans: need 1 <= k <= number of points");
  }
  Rng rng(seed);
  KMeansResult r;
  r.centres.resize(k, points.cols());
  // k-means++: each next centre drawn with probability ~ D(x)^2.
  r.centres.row(0) = points.row(static_cast<Eigen::Index>(rng.below(n)));
  Eigen::VectorXd d2(n);
  for (Eigen::Index i = 0; i < n; ++i)
    d2[i] = (points.row(i) - r.centres.row(0)).squaredNorm();
  for (int c = 1; c < k; ++c) {
    const double total = d2.sum();
    Eigen::Index pick = 0;
    if (total > 0) {
      double target = rng.uniform() * total;
      pick = n - 1;
      for (Eigen::Index i = 0; i < n; ++i) {
        target -= d2[i];
        if (target < 0 && d2[i] > 0) {
          pick = i;
          break;
        }
      }
    } else {
      pick = static_cast<Eigen::Index>(rng.below(n));  // all points equal
    }
    r.centres.row(c) = points.row(pick);
    for (Eigen::Index i = 0; i < n; ++i)
      d2[i] = std::min(d2[i], (points.row(i) - r.centres.row(c)).squaredNorm());
  }

  r.assignment.assign(n, -1);
  for (r.iterations = 1; r.iterations <= max_iterations; ++r.iterations) {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      const int c = nearest(r.centres, points, i).first;
      if (c != r.assignment[i]) {
        r.assignment[i] = c;
        changed = true;
      }
    }
    if (!changed) break;
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(k, points.cols());
    Eigen::VectorXi count = Eigen::VectorXi::Zero(k);
    for (Eigen::Index i = 0; i < n; ++i) {
      sum.row(r.assignment[i]) += points.row(i);
      ++count[r.assignment[i]];
    }
    for (int c = 0; c < k; ++c) {
      if (count[c] > 0) {
        r.centres.row(c) = sum.row(c) / count[c];
        continue;
      }
      // An empty cluster restarts at the point worst served by its centre.
      Eigen::Index far = 0;
      double far_d = -1;
      for (Eigen::Index i = 0; i < n; ++i) {
        const double d =
            (points.row(i) - r.centres.row(r.assignment[i])).squaredNorm();
        if (d > far_d) {
          far_d = d;
          far = i;
        }
      }
      r.centres.row(c) = points.row(far);
      r.assignment[far] = c;
    }
  }
  r.iterations = std::min(r.iterations, max_iterations);
  r.inertia = 0;
  for (Eigen::Index i = 0; i < n; ++i)
    r.inertia += (points.row(i) - r.centres.row(r.assignment[i])).squaredNorm();
  return r;
}

}  // namespace pushlab
