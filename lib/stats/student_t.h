#pragma once

namespace pushlab {

// The Student-t distribution, for t-based confidence intervals. None of the
// project's libraries has it (Boost is not a dependency), so it is computed
// here from the regularized incomplete beta function (continued fraction).

// I_x(a, b) for a, b > 0 and x in [0, 1].
double regularized_incomplete_beta(double a, double b, double x);
// P(T <= t) for T ~ t(dof), dof > 0.
double student_t_cdf(double t, double dof);
// The t with P(T <= t) = p, p in (0, 1), dof > 0; accurate to ~1e-12.
double student_t_quantile(double p, double dof);
// Standard normal quantile (dof = infinity).
double normal_quantile(double p);

}  // namespace pushlab
