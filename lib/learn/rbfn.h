#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

namespace pushlab {

// A radial basis function network on 3-D (standardised) inputs: Gaussian
// kernels (Eq. 5.1) with one width sigma, summed linearly (no bias, so the
// output falls to 0 far from the data, as section 5.2.3 relies on).
// Centres are kept as three coordinate arrays so that one evaluation is a
// few vectorised array operations over all kernels.
struct Rbfn {
  Eigen::ArrayXd cx, cy, cz;  // kernel centres
  Eigen::ArrayXd weights;
  double sigma = 1;

  Eigen::Index kernels() const { return cx.size(); }
  double evaluate(const Eigen::Vector3d& z) const {
    const double scale = -0.5 / (sigma * sigma);
    return (weights * (((cx - z[0]).square() + (cy - z[1]).square() +
                        (cz - z[2]).square()) *
                       scale)
                          .exp())
        .sum();
  }
};

// The n x k design matrix of the kernels at the rows of `inputs` (n x 3).
Eigen::MatrixXd rbfn_design(const Rbfn& net, const Eigen::MatrixXd& inputs);

// Trains a network on `inputs` (n x 3) and `targets` (n): centres by
// k-means (seeded) with `kernels` clusters (at most n), output weights by
// linear least squares (minimum-norm where the kernels are nearly
// dependent).
Rbfn train_rbfn(const Eigen::MatrixXd& inputs, const Eigen::VectorXd& targets,
                int kernels, double sigma, uint64_t seed);

// Mean squared error of `net` on a data set.
double rbfn_mse(const Rbfn& net, const Eigen::MatrixXd& inputs,
                const Eigen::VectorXd& targets);

}  // namespace pushlab
