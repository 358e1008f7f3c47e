#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace pushlab {

// One fitted parameter with its uncertainty (docs/methods.md section 3).
struct FitParameter {
  std::string name;
  double value = 0;
  double se = 0;
  double ci_low = 0, ci_high = 0;  // 95 %
};

// A fitted law: its parameters, their covariance (in the reported units),
// the goodness of fit and the data it used.
struct LawFit {
  std::vector<FitParameter> params;
  Eigen::MatrixXd covariance;
  double r2 = 0;
  double resid_sd = 0;
  double t_quantile = 0;  // the quantile the intervals use
  long n = 0;             // points fitted
  long dof = 0;
  std::vector<double> x, y, residuals;  // the points fitted, in order
};

}  // namespace pushlab
