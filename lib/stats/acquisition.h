#pragma once

// Acquisition rules of a Bayesian search (docs/methods.md section 10): how
// much a push at a direction with posterior mean `mean` and sd `sd` is worth.

namespace pushlab {

// Standard normal density and distribution function.
double normal_pdf(double z);
double normal_cdf(double z);

// Expected improvement over `incumbent` by more than `xi`:
// EI = (mean - incumbent - xi) Phi(z) + sd phi(z), z = (mean - incumbent -
// xi) / sd; max(0, mean - incumbent - xi) where sd = 0.
double expected_improvement(double mean, double sd, double incumbent,
                            double xi);

// Upper confidence bound: mean + kappa sd.
double upper_confidence_bound(double mean, double sd, double kappa);

}  // namespace pushlab
