#pragma once

// A Gaussian-process regression on Eigen (docs/methods.md section 10): a
// Matérn 5/2 kernel with one length scale per input, a constant prior mean
// and a noise term. Repeated inputs are aggregated into their mean and count,
// with noise variance sigma_n^2 / n: exact for a GP whose inputs repeat, and
// what makes 10,000 pushes on a grid of a few hundred directions cheap.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

namespace pushlab {

// The observations of a GP, one entry per distinct input.
struct GpData {
  Eigen::MatrixXd inputs;  // m x d, distinct rows, sorted lexicographically
  Eigen::VectorXd means;   // mean of the observations at each input
  Eigen::VectorXd counts;  // how many observations each mean is over (>= 1)
  // Per input, the sum of squared deviations of its observations from their
  // mean: the noise the repeats show.
  Eigen::VectorXd within_ss;
  long n = 0;  // observations in all
};

// Groups equal rows of `inputs` (n x d, exact comparison) with their values.
GpData aggregate_observations(const Eigen::MatrixXd& inputs,
                              const Eigen::VectorXd& values);

struct GpHyperparameters {
  Eigen::VectorXd length_scales;  // per input, in the inputs' units
  double signal_sd = 1;           // sigma_f
  double noise_sd = 0.1;          // sigma_n of one observation
};

// One input of a GP: a vector or a row of an input matrix, without a copy
// (the kernel is evaluated millions of times).
using GpPoint = Eigen::Ref<const Eigen::VectorXd, 0, Eigen::InnerStride<>>;

// Matérn 5/2: k(r) = sigma_f^2 (1 + sqrt5 r + 5 r^2 / 3) exp(-sqrt5 r), r the
// distance scaled by the length scales; correlation = k / sigma_f^2.
double matern52_correlation(const GpPoint& a, const GpPoint& b,
                            const Eigen::VectorXd& length_scales);

// The posterior of the latent function at one input (variance without the
// observation noise).
struct GpPrediction {
  double mean = 0, variance = 0;
};

class GaussianProcess {
 public:
  // prior_mean: the constant mean of the prior (the fit uses the data's).
  GaussianProcess(GpData data, GpHyperparameters hyper, double prior_mean);

  const GpData& data() const { return data_; }
  const GpHyperparameters& hyperparameters() const { return hyper_; }
  double prior_mean() const { return prior_mean_; }
  // log p(all n observations | hyperparameters), repeats included
  // (docs/methods.md 10).
  double log_marginal_likelihood() const { return log_likelihood_; }

  GpPrediction predict(const Eigen::VectorXd& input) const;
  // The posterior mean and variance at each row of `inputs`.
  struct Predictions {
    Eigen::VectorXd mean, variance;
  };
  Predictions predict_all(const Eigen::MatrixXd& inputs) const;
  // The same with V = L^-1 K(data, inputs) (m x t, L the Cholesky factor of
  // K + N): the posterior covariance of inputs i and j is
  // prior_covariance(i, j) - V_i' V_j, for batch updates and draws.
  struct Posterior {
    Eigen::VectorXd mean, variance;
    Eigen::MatrixXd whitened;
  };
  Posterior posterior_at(const Eigen::MatrixXd& inputs) const;
  // sigma_f^2 c(a, b).
  double prior_covariance(const GpPoint& a, const GpPoint& b) const;
  // Joint posterior covariance of the latent function at `inputs` (rows).
  Eigen::MatrixXd posterior_covariance(const Eigen::MatrixXd& inputs) const;
  // The same hyperparameters with one more observation of `value` at
  // `input` (the kriging believer of a batch: value = the posterior mean).
  GaussianProcess with_observation(const Eigen::VectorXd& input,
                                   double value) const;

 private:
  Eigen::VectorXd correlations(const Eigen::VectorXd& input) const;
  // sigma_f^2 c(data inputs, inputs): m x t.
  Eigen::MatrixXd cross_covariance(const Eigen::MatrixXd& inputs) const;

  GpData data_;
  GpHyperparameters hyper_;
  double prior_mean_ = 0;
  Eigen::LLT<Eigen::MatrixXd> chol_;  // of K + N, signal variance included
  Eigen::VectorXd weights_;           // (K + N)^-1 (means - prior_mean)
  double log_likelihood_ = 0;
};

// Bounds and starts of the marginal-likelihood fit.
struct GpFitOptions {
  Eigen::VectorXd length_lower, length_upper;  // per input, > 0
  double noise_ratio_lower = 1e-4;             // lambda = sigma_n^2 / sigma_f^2
  double noise_ratio_upper = 10;
  // Extra starts besides the fixed ones (e.g. the previous fit's), and the
  // Nelder-Mead budget per start.
  std::vector<GpHyperparameters> warm_starts;
  int evaluations_per_start = 150;
  // Above this many distinct inputs the hyperparameters are fitted on an
  // evenly strided subset of them (the posterior always uses all).
  int max_fit_inputs = 150;
};

// Maximises the log marginal likelihood over the length scales and lambda,
// the signal variance profiled out in closed form (docs/methods.md 10), by
// Nelder-Mead in log space from deterministic starts. The prior mean is the
// mean of all observations. Fewer than 3 distinct inputs: no fit, the
// length scales at the geometric middle of their bounds and lambda = 0.1.
GaussianProcess fit_gaussian_process(const GpData& data,
                                     const GpFitOptions& options);

}  // namespace pushlab
