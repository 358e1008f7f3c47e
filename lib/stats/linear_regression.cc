#include "pushlab/stats/linear_regression.h"

#include <Eigen/QR>
#include <cmath>
#include <limits>
#include <string>

#include "pushlab/stats/student_t.h"

namespace pushlab {

std::optional<LinearFit> fit_linear(const Eigen::MatrixXd& x,
                                    const Eigen::VectorXd& y,
                                    const std::vector<std::string>& names,
                                    DesignProblem* problem, double level) {
  const long n = x.rows(), p = x.cols();
  auto fail = [&](std::string what) -> std::optional<LinearFit> {
    if (problem) problem->what = std::move(what);
    return std::nullopt;
  };
  if (n < p + 1) {
    return fail("only " + std::to_string(n) + " point" + (n == 1 ? "" : "s") +
                " for " + std::to_string(p) + " parameters: at least " +
                std::to_string(p + 1) + " are needed for an uncertainty");
  }
  // Column-pivoting QR finds the rank; a threshold relative to the
  // largest column norm flags exactly and nearly collinear columns.
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(x);
  qr.setThreshold(1e-10);
  if (qr.rank() < p) {
    // The column pivoted last is the one the others explain.
    const long dropped = qr.colsPermutation().indices()(p - 1);
    return fail("the columns are collinear (rank " + std::to_string(qr.rank()) +
                " of " + std::to_string(p) + "): '" + names.at(dropped) +
                "' is not identifiable from the others");
  }
  LinearFit f;
  f.n = n;
  f.dof = n - p;
  f.beta = qr.solve(y);
  f.residuals = y - x * f.beta;
  const double rss = f.residuals.squaredNorm();
  const double tss = (y.array() - y.mean()).square().sum();
  f.r2 = tss > 0 ? 1 - rss / tss : std::numeric_limits<double>::quiet_NaN();
  f.resid_sd = std::sqrt(rss / f.dof);
  // (X'X)^-1 = P R^-1 R^-T P' from the QR factors, without forming X'X.
  const Eigen::MatrixXd r =
      qr.matrixR().topLeftCorner(p, p).triangularView<Eigen::Upper>();
  const Eigen::MatrixXd r_inv =
      r.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(p, p));
  const Eigen::MatrixXd unpermuted = r_inv * r_inv.transpose();
  const auto& perm = qr.colsPermutation();
  f.covariance = perm * unpermuted * perm.transpose();
  f.covariance *= f.resid_sd * f.resid_sd;
  f.t_quantile =
      student_t_quantile(0.5 + level / 2, static_cast<double>(f.dof));
  f.se = f.covariance.diagonal().cwiseSqrt();
  f.ci_low = f.beta - f.t_quantile * f.se;
  f.ci_high = f.beta + f.t_quantile * f.se;
  return f;
}

}  // namespace pushlab
