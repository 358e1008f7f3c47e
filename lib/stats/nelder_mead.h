#pragma once

#include <Eigen/Core>
#include <functional>

namespace pushlab {

struct NelderMeadResult {
  Eigen::VectorXd x;
  double value = 0;
  int evaluations = 0;
};

// Minimises `f` inside the box [lower, upper] by the Nelder-Mead simplex
// (reflection 1, expansion 2, contraction 0.5, shrink 0.5), every trial point
// clamped into the box: deterministic, no derivatives, for the few
// hyperparameters of a fit. The first simplex steps `step` along each axis
// from `start`; stops after `max_evaluations` or when the simplex's values
// span less than `tolerance`.
NelderMeadResult nelder_mead(
    const std::function<double(const Eigen::VectorXd&)>& f,
    const Eigen::VectorXd& start, const Eigen::VectorXd& lower,
    const Eigen::VectorXd& upper, double step, int max_evaluations,
    double tolerance = 1e-7);

}  // namespace pushlab
