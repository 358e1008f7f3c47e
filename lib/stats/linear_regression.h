#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace pushlab {

// Ordinary least squares y = X beta with the classical uncertainty:
// s^2 = RSS / (n - p), Cov(beta) = s^2 (X'X)^-1, t-based 95 % intervals.
struct LinearFit {
  Eigen::VectorXd beta;
  Eigen::MatrixXd covariance;  // of beta
  Eigen::VectorXd se, ci_low, ci_high;
  Eigen::VectorXd residuals;
  double r2 = 0;          // 1 - RSS / TSS (about the mean); NaN when TSS = 0
  double resid_sd = 0;    // s
  double t_quantile = 0;  // t_{0.975, n - p}
  long n = 0;
  long dof = 0;
};

// Why a design cannot be fitted; empty when it can.
struct DesignProblem {
  std::string what;
};

// Fits y = X beta. Fewer rows than p + 1 (no residual degree of freedom) or
// a rank-deficient X (collinear columns, e.g. a single x value) is a
// problem, reported by `problem` with `names` of the columns, never a fit.
std::optional<LinearFit> fit_linear(const Eigen::MatrixXd& x,
                                    const Eigen::VectorXd& y,
                                    const std::vector<std::string>& names,
                                    DesignProblem* problem,
                                    double level = 0.95);

}  // namespace pushlab
