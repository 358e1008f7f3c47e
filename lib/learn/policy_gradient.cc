#include "pushlab/learn/policy_gradient.h"

#include <Eigen/Dense>

namespace pushlab {

Eigen::VectorXd reinforce_gradient(const Eigen::MatrixXd& e,
                                   const Eigen::VectorXd& r, double b) {
  return e.transpose() * (r.array() - b).matrix() /
         static_cast<double>(e.rows());
}

NaturalGradient enac_natural_gradient(const Eigen::MatrixXd& e,
                                      const Eigen::VectorXd& r) {
  Eigen::MatrixXd psi(e.rows(), e.cols() + 1);
  psi.leftCols(e.cols()) = e;
  psi.col(e.cols()).setOnes();
  // Householder QR with pivoting: the normal equations (Psi^T Psi) of
  // Eq. 5.33 would square the condition number.
  const Eigen::VectorXd sol = psi.colPivHouseholderQr().solve(r);
  return {sol.head(e.cols()), sol[e.cols()]};
}

NaturalGradient enac_natural_gradient_fisher(const Eigen::MatrixXd& e,
                                             const Eigen::VectorXd& r) {
  const double m = static_cast<double>(e.rows());
  const Eigen::MatrixXd F = e.transpose() * e / m;  // <e e^T>
  const Eigen::VectorXd g = e.transpose() * r / m;  // <e R>
  const double r_bar = r.mean();
  const Eigen::VectorXd phi = e.colwise().mean().transpose();  // <e>
  // b = Q (r_bar - phi^T F^-1 g), Q = (1 + phi^T (m F - phi phi^T)^-1 phi) / m
  // with Algorithm 3's F and phi as sums over the m episodes, i.e. m F and
  // m phi here.
  const Eigen::MatrixXd mF = m * F;
  const Eigen::VectorXd mphi = m * phi;
  const double q =
      (1 + mphi.dot((m * mF - mphi * mphi.transpose()).ldlt().solve(mphi))) / m;
  const double b = q * (m * r_bar - mphi.dot(mF.ldlt().solve(m * g)));
  NaturalGradient out;
  out.w = mF.ldlt().solve(m * g - mphi * b);
  out.J = b;
  return out;
}

}  // namespace pushlab
