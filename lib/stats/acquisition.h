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

// Augmented expected improvement (Huang, Allen, Notz and Zeng 2006), for
// noisy observations: EI x (1 - noise_sd / sqrt(sd^2 + noise_sd^2)). The
// factor is 0 where the posterior is already as sure as one more push could
// make it and tends to 1 where it knows little, so a noisy incumbent is not
// pushed again and again for the sake of its own noise. (Its incumbent is the
// posterior mean at the observed input with the largest mean - sd.)
double augmented_expected_improvement(double mean, double sd, double incumbent,
                                      double xi, double noise_sd);

// Upper confidence bound: mean + kappa sd.
double upper_confidence_bound(double mean, double sd, double kappa);

}  // namespace pushlab
