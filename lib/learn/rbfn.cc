#include "pushlab/learn/rbfn.h"

#include <Eigen/QR>
#include <algorithm>

#include "pushlab/learn/kmeans.h"

namespace pushlab {

Eigen::MatrixXd rbfn_design(const Rbfn& net, const Eigen::MatrixXd& inputs) {
  const double scale = -0.5 / (net.sigma * net.sigma);
  Eigen::MatrixXd phi(inputs.rows(), net.kernels());
  for (Eigen::Index i = 0; i < inputs.rows(); ++i) {
    phi.row(i) =
        (((net.cx - inputs(i, 0)).square() + (net.cy - inputs(i, 1)).square() +
          (net.cz - inputs(i, 2)).square()) *
         scale)
            .exp()
            .matrix()
            .transpose();
  }
  return phi;
}

Rbfn train_rbfn(const Eigen::MatrixXd& inputs, const Eigen::VectorXd& targets,
                int kernels, double sigma, uint64_t seed) {
  const int k = std::min<int>(kernels, static_cast<int>(inputs.rows()));
  const KMeansResult clusters = kmeans(inputs, k, seed);
  Rbfn net;
  net.sigma = sigma;
  net.cx = clusters.centres.col(0).array();
  net.cy = clusters.centres.col(1).array();
  net.cz = clusters.centres.col(2).array();
  const Eigen::MatrixXd phi = rbfn_design(net, inputs);
  // Wide kernels on a dense grid are nearly collinear: the complete
  // orthogonal decomposition gives the minimum-norm least-squares weights
  // instead of huge cancelling ones that would extrapolate wildly.
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(phi);
  cod.setThreshold(1e-10);
  net.weights = cod.solve(targets).array();
  return net;
}

double rbfn_mse(const Rbfn& net, const Eigen::MatrixXd& inputs,
                const Eigen::VectorXd& targets) {
  if (inputs.rows() == 0) return 0;
  double sum = 0;
  for (Eigen::Index i = 0; i < inputs.rows(); ++i) {
    const double e = net.evaluate(inputs.row(i).transpose()) - targets[i];
    sum += e * e;
  }
  return sum / static_cast<double>(inputs.rows());
}

}  // namespace pushlab
