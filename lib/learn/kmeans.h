#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace pushlab {

struct KMeansResult {
  Eigen::MatrixXd centres;      // k x dim
  std::vector<int> assignment;  // cluster of each point
  int iterations = 0;           // Lloyd iterations until stable
  double inertia = 0;           // sum of squared distances to centres
};

// k-means (section 5.2.1: the prototypes of an RBFN are cluster centres):
// k-means++ seeding from `seed`, then Lloyd iterations until no point
// changes cluster (or max_iterations). Deterministic: the same points,
// k and seed give the same centres bit for bit. Ties go to the lower
// index; an emptied cluster takes the point farthest from its centre.
// Requires 1 <= k <= points.rows().
KMeansResult kmeans(const Eigen::MatrixXd& points, int k, uint64_t seed,
                    int max_iterations = 300);

}  // namespace pushlab
