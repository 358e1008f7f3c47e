// The search for the best push direction (docs/methods.md 10): the GP
// against closed forms, the acquisition against hand computations, and the
// suggestions on a known reward surface.

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <set>

#include "pushlab/io/input_error.h"
#include "pushlab/rewards/direction_lattice.h"
#include "pushlab/rewards/direction_search.h"
#include "pushlab/stats/acquisition.h"
#include "pushlab/stats/gaussian_process.h"
#include "pushlab/stats/nelder_mead.h"

namespace pushlab {
namespace {

GpData one_dimensional(std::vector<double> x, std::vector<double> y) {
  Eigen::MatrixXd in(static_cast<Eigen::Index>(x.size()), 1);
  Eigen::VectorXd v(static_cast<Eigen::Index>(y.size()));
  for (size_t i = 0; i < x.size(); ++i) {
    in(static_cast<Eigen::Index>(i), 0) = x[i];
    v[static_cast<Eigen::Index>(i)] = y[i];
  }
  return aggregate_observations(in, v);
}

GpHyperparameters hyper(double length, double signal_sd, double noise_sd) {
  GpHyperparameters h;
  h.length_scales = Eigen::VectorXd::Constant(1, length);
  h.signal_sd = signal_sd;
  h.noise_sd = noise_sd;
  return h;
}

Eigen::VectorXd at(double x) { return Eigen::VectorXd::Constant(1, x); }

TEST(GaussianProcess, Matern52AtOneLengthScale) {
  // r = 1: (1 + sqrt5 + 5/3) exp(-sqrt5).
  const double expected =
      (1 + std::sqrt(5.0) + 5.0 / 3) * std::exp(-std::sqrt(5.0));
  EXPECT_NEAR(matern52_correlation(at(3), at(5), at(2)), expected, 1e-15);
  EXPECT_DOUBLE_EQ(matern52_correlation(at(3), at(3), at(2)), 1.0);
}

TEST(GaussianProcess, OnePointPosteriorByHand) {
  // One observation y = 3 at x = 0, prior mean 1, sigma_f = 2, sigma_n =
  // 0.5: at x*, k = 4 c, mean = 1 + k (3 - 1) / (4 + 0.25), variance = 4 -
  // k^2 / 4.25.
  GaussianProcess gp(one_dimensional({0}, {3}), hyper(1, 2, 0.5), 1);
  const double c = (1 + std::sqrt(5.0) + 5.0 / 3) * std::exp(-std::sqrt(5.0));
  const GpPrediction p = gp.predict(at(1));
  EXPECT_NEAR(p.mean, 1 + 4 * c * 2 / 4.25, 1e-12);
  EXPECT_NEAR(p.variance, 4 - 16 * c * c / 4.25, 1e-12);
  // At the point itself: the noisy observation shrunk towards the prior.
  EXPECT_NEAR(gp.predict(at(0)).mean, 1 + 4 * 2 / 4.25, 1e-9);
  EXPECT_NEAR(gp.predict(at(0)).variance, 4 - 16 / 4.25, 1e-9);
  // Far away: the prior.
  EXPECT_NEAR(gp.predict(at(100)).mean, 1, 1e-12);
  EXPECT_NEAR(gp.predict(at(100)).variance, 4, 1e-12);
}

TEST(GaussianProcess, TwoPointPosteriorByHand) {
  // y = (1, -1) at x = 0, 2 with length 2 (r = 1 between them), prior mean
  // 0, sigma_f = 1, sigma_n = 0.1: K = [[1.01, c], [c, 1.01]].
  GaussianProcess gp(one_dimensional({0, 2}, {1, -1}), hyper(2, 1, 0.1), 0);
  const double c = (1 + std::sqrt(5.0) + 5.0 / 3) * std::exp(-std::sqrt(5.0));
  // At x* = 1 (r = 0.5 to both), k* = (c5, c5): by symmetry the mean is 0
  // and the variance 1 - 2 c5^2 / (1.01 + c).
  const double r = 0.5;
  const double c5 =
      (1 + std::sqrt(5.0) * r + 5 * r * r / 3) * std::exp(-std::sqrt(5.0) * r);
  const GpPrediction p = gp.predict(at(1));
  EXPECT_NEAR(p.mean, 0, 1e-12);
  EXPECT_NEAR(p.variance, 1 - 2 * c5 * c5 / (1.01 + c), 1e-12);
  // At x* = 0: k* = (1, c); K^-1 y = (1, -1) / (1.01 - c).
  const GpPrediction q = gp.predict(at(0));
  EXPECT_NEAR(q.mean, (1 - c) / (1.01 - c), 1e-12);
  const double det = 1.01 * 1.01 - c * c;
  EXPECT_NEAR(q.variance, 1 - (1.01 * (1 + c * c) - 2 * c * c) / det, 1e-12);
}

TEST(GaussianProcess, RepeatsAreTheirMeanWithReducedNoise) {
  // Four pushes at x = 0 (mean 2) equal one of 2 with noise variance / 4;
  // the likelihood adds the within-direction term by hand.
  const GpData repeated = one_dimensional({0, 0, 0, 0}, {1, 2, 3, 2});
  ASSERT_EQ(repeated.inputs.rows(), 1);
  EXPECT_DOUBLE_EQ(repeated.means[0], 2);
  EXPECT_DOUBLE_EQ(repeated.counts[0], 4);
  EXPECT_DOUBLE_EQ(repeated.within_ss[0], 2);
  GaussianProcess four(repeated, hyper(1, 1, 0.5), 0);
  GaussianProcess one(one_dimensional({0}, {2}), hyper(1, 1, 0.25), 0);
  EXPECT_NEAR(four.predict(at(0.7)).mean, one.predict(at(0.7)).mean, 1e-12);
  EXPECT_NEAR(four.predict(at(0.7)).variance, one.predict(at(0.7)).variance,
              1e-12);
  // The likelihood of the four pushes themselves: y ~ N(0, 1 1' + 0.25 I),
  // the dense 4 x 4 Gaussian.
  Eigen::MatrixXd s = Eigen::MatrixXd::Constant(4, 4, 1.0);
  s.diagonal().array() += 0.25;
  Eigen::Vector4d y(1, 2, 3, 2);
  const double expected =
      -0.5 * (y.dot(s.inverse() * y) + std::log(s.determinant()) +
              4 * std::log(2 * M_PI));
  EXPECT_NEAR(four.log_marginal_likelihood(), expected, 1e-10);
}

TEST(GaussianProcess, BelieverObservationEqualsARefit) {
  GaussianProcess gp(one_dimensional({0, 2}, {1, -1}), hyper(2, 1, 0.1), 0);
  GaussianProcess direct(one_dimensional({0, 2, 2}, {1, -1, 0.5}),
                         hyper(2, 1, 0.1), 0);
  const GaussianProcess added = gp.with_observation(at(2), 0.5);
  EXPECT_NEAR(added.predict(at(1.3)).mean, direct.predict(at(1.3)).mean, 1e-12);
  EXPECT_NEAR(added.log_marginal_likelihood(), direct.log_marginal_likelihood(),
              1e-10);
}

TEST(GaussianProcess, FitRecoversTheNoiseOfRepeats) {
  // A flat function pushed 20 times at each of 5 inputs with known sd 0.3
  // (alternating +-0.3): the fitted noise sd is close to the repeats' sd.
  std::vector<double> x, y;
  for (int i = 0; i < 5; ++i) {
    for (int r = 0; r < 20; ++r) {
      x.push_back(i);
      y.push_back(std::sin(i) + (r % 2 ? 0.3 : -0.3));
    }
  }
  GpFitOptions o;
  o.length_lower = Eigen::VectorXd::Constant(1, 0.5);
  o.length_upper = Eigen::VectorXd::Constant(1, 40);
  const GaussianProcess gp = fit_gaussian_process(one_dimensional(x, y), o);
  // The ML noise of 100 values with per-input sample sd 0.3 * sqrt(20/19).
  EXPECT_NEAR(gp.hyperparameters().noise_sd, 0.3, 0.03);
  // and it interpolates the means.
  EXPECT_NEAR(gp.predict(at(2)).mean, std::sin(2), 0.05);
}

TEST(NelderMead, FindsTheMinimumOfAQuadraticInsideAndOnTheBox) {
  auto f = [](const Eigen::VectorXd& p) {
    return (p[0] - 1) * (p[0] - 1) + 3 * (p[1] + 2) * (p[1] + 2);
  };
  const NelderMeadResult inside =
      nelder_mead(f, Eigen::Vector2d(0, 0), Eigen::Vector2d(-5, -5),
                  Eigen::Vector2d(5, 5), 0.5, 400, 1e-12);
  EXPECT_NEAR(inside.x[0], 1, 1e-3);
  EXPECT_NEAR(inside.x[1], -2, 1e-3);
  const NelderMeadResult boxed =
      nelder_mead(f, Eigen::Vector2d(0, 0), Eigen::Vector2d(-5, -1),
                  Eigen::Vector2d(5, 5), 0.5, 400, 1e-12);
  EXPECT_NEAR(boxed.x[1], -1, 1e-9);
  EXPECT_NEAR(boxed.x[0], 1, 1e-3);
}

TEST(Acquisition, ExpectedImprovementByHand) {
  // mean = incumbent: EI = sd phi(0) = sd / sqrt(2 pi).
  EXPECT_NEAR(expected_improvement(1, 2, 1, 0), 2 / std::sqrt(2 * M_PI), 1e-15);
  // gain 1, sd 1: Phi(1) + phi(1) = 0.8413447460685429 + 0.24197072451914337.
  EXPECT_NEAR(expected_improvement(3, 1, 2, 0),
              0.8413447460685429 + 0.24197072451914337, 1e-14);
  // xi shifts the incumbent; sd 0 leaves the plain gain.
  EXPECT_NEAR(expected_improvement(3, 1, 1.5, 0.5),
              expected_improvement(3, 1, 2, 0), 1e-15);
  EXPECT_DOUBLE_EQ(expected_improvement(3, 0, 2, 0), 1);
  EXPECT_DOUBLE_EQ(expected_improvement(1, 0, 2, 0), 0);
  EXPECT_DOUBLE_EQ(upper_confidence_bound(1, 0.5, 2), 2);
}

TEST(Acquisition, MaximisedWhereTheHandComputationSays) {
  // One push y = 1 at x = 0, prior mean 0, sigma_f = 1, sigma_n = 0.1,
  // length 1: mean c(x) / 1.01, variance 1 - c(x)^2 / 1.01, incumbent
  // 1 / 1.01. By hand (Python, math.erfc): EI = 0.03970 at 0, 0.15097 at
  // 0.5, 0.15542 at 1, 0.12811 at 1.5, 0.10677 at 2, 0.08932 at 3: the
  // maximum is one length scale from the push.
  GaussianProcess gp(one_dimensional({0}, {1}), hyper(1, 1, 0.1), 0);
  const double incumbent = gp.predict(at(0)).mean;
  EXPECT_NEAR(incumbent, 1 / 1.01, 1e-12);
  const std::vector<double> xs{0, 0.5, 1, 1.5, 2, 3};
  const std::vector<double> by_hand{0.039696240574660736, 0.1509694771689733,
                                    0.15541884495970687,  0.12810599667382094,
                                    0.10677409559051218,  0.08931660397057709};
  size_t arg = 0;
  double best = -1;
  for (size_t i = 0; i < xs.size(); ++i) {
    const GpPrediction p = gp.predict(at(xs[i]));
    const double ei =
        expected_improvement(p.mean, std::sqrt(p.variance), incumbent, 0);
    EXPECT_NEAR(ei, by_hand[i], 1e-9) << "x = " << xs[i];
    if (ei > best) {
      best = ei;
      arg = i;
    }
  }
  EXPECT_EQ(xs[arg], 1);
}

TEST(Acquisition, AugmentedExpectedImprovementByHand) {
  // EI 0.8413447460685429 + 0.24197072451914337 (gain 1, sd 1) times
  // 1 - 0.75 / sqrt(1 + 0.5625) = 1 - 0.75 / 1.25 = 0.4.
  EXPECT_NEAR(augmented_expected_improvement(3, 1, 2, 0, 0.75),
              0.4 * (0.8413447460685429 + 0.24197072451914337), 1e-14);
  // No noise: plain EI; a sure cell (sd 0) is worth nothing more.
  EXPECT_DOUBLE_EQ(augmented_expected_improvement(3, 1, 2, 0, 0),
                   expected_improvement(3, 1, 2, 0));
  EXPECT_DOUBLE_EQ(augmented_expected_improvement(3, 0, 2, 0, 0.5), 0);
}

TEST(Acquisition, SearchPicksTheLargestAcquisition) {
  // Pushes at theta = -15 (reward 0) and 15 (reward 1): the search's first
  // pick is the cell of the largest EI of its own posterior, and that is
  // beyond the better push (mean near it, sd larger).
  DirectionLattice lattice{{-15, 0, 15, 30}, {0}, {8}};
  SearchObservations obs;
  obs.commands.resize(2, 3);
  obs.commands << -15, 0, 8, 15, 0, 8;
  obs.rewards.resize(2);
  obs.rewards << 0, 1;
  SearchSettings s;
  s.surrogate = SurrogateKind::kReward;  // a GP of the reward itself
  s.rule = AcquisitionRule::kExpectedImprovement;
  s.best_draws = 0;
  const DirectionSearch search = search_directions(obs, lattice, s);
  double best = -1;
  size_t arg = 0;
  for (size_t c = 0; c < lattice.size(); ++c) {
    const double ei = expected_improvement(
        search.cells[c].mean, search.cells[c].sd, search.incumbent, 0);
    EXPECT_NEAR(search.cells[c].acquisition, ei, 1e-12);
    if (ei > best) {
      best = ei;
      arg = c;
    }
  }
  ASSERT_EQ(search.suggestions.size(), 1u);
  EXPECT_EQ(search.suggestions[0].cell, arg);
  // The incumbent is the larger posterior mean of the two pushes, at 15.
  EXPECT_NEAR(search.incumbent, search.cells[2].mean, 1e-12);
  EXPECT_EQ(lattice.command(arg)[0], 30);
}

// A smooth reward with its maximum at (theta, alpha) = (-30, 15), as the
// thesis's yaw grid: a paraboloid in cells.
double known_reward(double theta, double alpha) {
  const double dt = (theta + 30) / 15, da = (alpha - 15) / 15;
  return -0.05 * (dt * dt + 1.5 * da * da + 0.5 * dt * da);
}

TEST(DirectionSearch, SuggestionsConvergeToTheMaximumOfAKnownFunction) {
  const DirectionLattice lattice =
      make_lattice({-60, 60, 15}, {-60, 30, 15}, {8, 8, 0});
  SearchObservations obs;
  std::vector<Eigen::Vector3d> pushed{{0, 0, 8}, {-60, -60, 8}, {60, 30, 8}};
  SearchSettings s;
  s.surrogate = SurrogateKind::kReward;  // a GP of the reward itself
  s.best_draws = 0;
  for (int step = 0; step < 20; ++step) {
    obs.commands.resize(static_cast<Eigen::Index>(pushed.size()), 3);
    obs.rewards.resize(static_cast<Eigen::Index>(pushed.size()));
    for (size_t i = 0; i < pushed.size(); ++i) {
      obs.commands.row(static_cast<Eigen::Index>(i)) = pushed[i].transpose();
      obs.rewards[static_cast<Eigen::Index>(i)] =
          known_reward(pushed[i][0], pushed[i][1]);
    }
    const DirectionSearch search = search_directions(obs, lattice, s);
    pushed.push_back(lattice.command(search.suggestions[0].cell));
  }
  const DirectionSearch final_search = search_directions(obs, lattice, s);
  const Eigen::Vector3d best = lattice.command(final_search.best.cell);
  EXPECT_EQ(best[0], -30);
  EXPECT_EQ(best[1], 15);
  // The maximum itself has been pushed, far fewer than the 63 cells.
  EXPECT_TRUE(std::any_of(pushed.begin(), pushed.end(), [](const auto& p) {
    return p[0] == -30 && p[1] == 15;
  }));
}

TEST(DirectionSearch, BatchByKrigingBelieverIsDistinctCells) {
  const DirectionLattice lattice =
      make_lattice({-60, 60, 15}, {-60, 30, 15}, {8, 8, 0});
  SearchObservations obs;
  obs.commands.resize(3, 3);
  obs.commands << 0, 0, 8, -30, 15, 8, 30, -30, 8;
  obs.rewards.resize(3);
  obs.rewards << -0.05, 0, -0.3;
  SearchSettings s;
  s.surrogate = SurrogateKind::kReward;  // a GP of the reward itself
  s.batch = 4;
  s.best_draws = 200;
  const DirectionSearch search = search_directions(obs, lattice, s);
  ASSERT_EQ(search.suggestions.size(), 4u);
  std::set<size_t> cells;
  for (const auto& g : search.suggestions) cells.insert(g.cell);
  EXPECT_EQ(cells.size(), 4u);
  // The second pick is the one a refit with the first answered by its mean
  // would make: the same acquisition, from the GP with that observation.
  const Eigen::Vector3d first = lattice.command(search.suggestions[0].cell);
  const GaussianProcess believer = search.gps.front().with_observation(
      search_input(first, false), search.suggestions[0].mean);
  Eigen::MatrixXd pushed(4, 2);
  pushed << 0, 0, -30, 15, 30, -30, first[0], first[1];
  const auto at_pushed = believer.predict_all(pushed);
  Eigen::Index inc = 0;
  (at_pushed.mean - at_pushed.variance.cwiseSqrt()).maxCoeff(&inc);
  double best_value = -INFINITY;
  size_t second = 0;
  for (size_t c = 0; c < lattice.size(); ++c) {
    if (c == search.suggestions[0].cell) continue;
    const GpPrediction p =
        believer.predict(search_input(lattice.command(c), false));
    const double a = augmented_expected_improvement(
        p.mean, std::sqrt(p.variance), at_pushed.mean[inc], 0,
        believer.hyperparameters().noise_sd);
    if (a > best_value) best_value = a, second = c;
  }
  EXPECT_EQ(search.suggestions[1].cell, second);
  EXPECT_NEAR(search.suggestions[1].acquisition, best_value, 1e-9);
  // The believed best is the best push's cell.
  EXPECT_EQ(lattice.command(search.best.cell)[0], -30);
  EXPECT_EQ(lattice.command(search.best.cell)[1], 15);
}

TEST(DirectionSearch, BelievedBestIntervalOnAWholeGrid) {
  // Every cell pushed three times, the known reward plus +-0.005: the
  // posterior draws put the best at (-30, 15) or a neighbour, most often
  // at (-30, 15) itself.
  const DirectionLattice lattice =
      make_lattice({-60, 60, 15}, {-60, 30, 15}, {8, 8, 0});
  SearchObservations obs;
  const auto n = static_cast<Eigen::Index>(3 * lattice.size());
  obs.commands.resize(n, 3);
  obs.rewards.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d c = lattice.command(static_cast<size_t>(i / 3));
    obs.commands.row(i) = c.transpose();
    obs.rewards[i] = known_reward(c[0], c[1]) + 0.005 * ((i % 3) - 1);
  }
  SearchSettings s;
  s.surrogate = SurrogateKind::kReward;  // a GP of the reward itself
  const DirectionSearch search = search_directions(obs, lattice, s);
  EXPECT_EQ(lattice.command(search.best.cell), Eigen::Vector3d(-30, 15, 8));
  ASSERT_TRUE(search.best.probability);
  EXPECT_GT(*search.best.probability, 0.5);
  const auto& ci = *search.best.interval;
  EXPECT_GE(ci[0][0], -45);
  EXPECT_LE(ci[0][1], -15);
  EXPECT_GE(ci[1][0], 0);
  EXPECT_LE(ci[1][1], 30);
  EXPECT_EQ(ci[2][0], 8);
  // The noise: the repeats' sample sd is 0.005; the fit also takes up what
  // the Matérn mean does not follow of the paraboloid.
  EXPECT_NEAR(search.gps.front().hyperparameters().noise_sd, 0.005, 0.002);
}

TEST(DirectionLattice, OrderNeighboursAndAxesOfATable) {
  const DirectionLattice l =
      make_lattice({-60, 60, 15}, {-60, 30, 15}, {2, 4, 1});
  EXPECT_EQ(l.size(), 9u * 7u * 3u);
  // The thesis's order: P_l, then theta, then alpha.
  EXPECT_EQ(l.command(0), Eigen::Vector3d(-60, -60, 2));
  EXPECT_EQ(l.command(1), Eigen::Vector3d(-60, -45, 2));
  EXPECT_EQ(l.command(7), Eigen::Vector3d(-45, -60, 2));
  EXPECT_EQ(l.command(63), Eigen::Vector3d(-60, -60, 3));
  EXPECT_EQ(*l.find(-30, 15, 3), 63u + 2 * 7 + 5);
  EXPECT_FALSE(l.find(-31, 15, 3));
  EXPECT_EQ(l.cell_distance(*l.find(-30, 15, 3), *l.find(-15, 0, 3)), 1);
  EXPECT_EQ(l.cell_distance(*l.find(-30, 15, 3), *l.find(0, 15, 4)), 2);
  std::vector<PushRow> rows(3);
  rows[0].theta_deg = -30;
  rows[1].theta_deg = 0;
  rows[2].theta_deg = 30;
  const LatticeAxis theta = axis_of_pushes(rows, 0, "t.csv");
  EXPECT_EQ(theta.lo, -30);
  EXPECT_EQ(theta.hi, 30);
  EXPECT_EQ(theta.step, 30);
  rows[2].theta_deg = 45;
  EXPECT_THROW(axis_of_pushes(rows, 0, "t.csv"), InputError);
  EXPECT_THROW(check_lattice_axis({0, 10, 3}, "theta"), SettingError);
}

}  // namespace
}  // namespace pushlab
