// lib/learn and `pushlab simulate` / `pushlab learn` (issue 7, docs/methods.md
// 6).

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>

#include "pushlab/io/push_table_reader.h"
#include "pushlab/learn/enac.h"
#include "pushlab/learn/kmeans.h"
#include "pushlab/learn/learning_curve.h"
#include "pushlab/learn/policy_gradient.h"
#include "pushlab/learn/push_environment.h"
#include "pushlab/learn/rbfn.h"
#include "pushlab/learn/reinforce.h"
#include "pushlab/learn/simulator.h"
#include "pushlab/learn/simulator_json.h"
#include "test_support.h"

namespace pushlab {
namespace {

using test::q;

// --- RBFN and k-means ------------------------------------------------------

double smooth_function(double a, double b, double c) {
  return std::sin(a) * std::cos(b) + 0.5 * c * c;
}

// Stated accuracy: 125 kernels (k-means over a 12^3 grid on [-1.5, 1.5]^3)
// of the simulator's width sigma = 1 reproduce f = sin(z1) cos(z2) + z3^2 / 2
// (range about -1..2.1) with an RMS error below 0.015 and a maximum error
// below 0.06 at 2000 random points inside [-1.2, 1.2]^3, none of them
// training points (measured: 0.0089 and 0.034).
TEST(Rbfn, ReproducesASmoothFunctionWithinTheStatedError) {
  const int g = 12;
  Eigen::MatrixXd x(g * g * g, 3);
  Eigen::VectorXd y(x.rows());
  int i = 0;
  for (int a = 0; a < g; ++a)
    for (int b = 0; b < g; ++b)
      for (int c = 0; c < g; ++c, ++i) {
        x.row(i) << -1.5 + 3.0 * a / (g - 1), -1.5 + 3.0 * b / (g - 1),
            -1.5 + 3.0 * c / (g - 1);
        y[i] = smooth_function(x(i, 0), x(i, 1), x(i, 2));
      }
  const Rbfn net = train_rbfn(x, y, 125, 1.0, 7);
  ASSERT_EQ(net.kernels(), 125);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  double ss = 0, worst = 0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d z(u(rng), u(rng), u(rng));
    const double e = net.evaluate(z) - smooth_function(z[0], z[1], z[2]);
    ss += e * e;
    worst = std::max(worst, std::fabs(e));
  }
  EXPECT_LT(std::sqrt(ss / 2000), 0.015);
  EXPECT_LT(worst, 0.06);
}

TEST(Rbfn, EvaluatesEquation51) {
  Rbfn net;
  net.sigma = 0.5;
  net.cx = Eigen::ArrayXd::Constant(2, 0.0);
  net.cy = Eigen::ArrayXd::Constant(2, 0.0);
  net.cz = Eigen::ArrayXd::Constant(2, 0.0);
  net.cx[1] = 1;
  net.weights = Eigen::ArrayXd(2);
  net.weights << 2, -1;
  const Eigen::Vector3d z(0.5, 0.25, 0);
  // |z - c0|^2 = 0.3125, |z - c1|^2 = 0.3125; 2 sigma^2 = 0.5.
  const double expected = 2 * std::exp(-0.3125 / 0.5) - std::exp(-0.3125 / 0.5);
  EXPECT_NEAR(net.evaluate(z), expected, 1e-15);
  const Eigen::MatrixXd phi = rbfn_design(net, z.transpose());
  EXPECT_NEAR(phi(0, 0), std::exp(-0.625), 1e-15);
}

TEST(KMeans, FindsSeparatedClustersAndIsDeterministic) {
  const Eigen::Vector3d truth[3] = {{0, 0, 0}, {10, 0, 0}, {0, 10, 5}};
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0, 0.5);
  Eigen::MatrixXd x(300, 3);
  Eigen::Vector3d mean[3] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                             Eigen::Vector3d::Zero()};
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d p =
        truth[i % 3] + Eigen::Vector3d(n(rng), n(rng), n(rng));
    x.row(i) = p.transpose();
    mean[i % 3] += p / 100.0;
  }
  for (uint64_t seed : {1u, 2u, 99u}) {
    const KMeansResult r = kmeans(x, 3, seed);
    // Every cluster's centre is exactly the mean of its generated points.
    for (int c = 0; c < 3; ++c) {
      const int k = r.assignment[c];  // point c belongs to generated cluster c
      EXPECT_NEAR((r.centres.row(k).transpose() - mean[c]).norm(), 0, 1e-12);
      for (int i = c; i < 300; i += 3) EXPECT_EQ(r.assignment[i], k);
    }
  }
  // Ambiguous data (uniform points, k = 10): the same seed, the same bits.
  std::uniform_real_distribution<double> u(0, 1);
  Eigen::MatrixXd y(500, 3);
  for (Eigen::Index i = 0; i < y.size(); ++i) y.data()[i] = u(rng);
  const KMeansResult a = kmeans(y, 10, 5), b = kmeans(y, 10, 5);
  EXPECT_EQ(a.assignment, b.assignment);
  EXPECT_EQ(0, std::memcmp(a.centres.data(), b.centres.data(),
                           sizeof(double) * a.centres.size()));
  EXPECT_THROW(kmeans(y, 0, 1), std::invalid_argument);
  EXPECT_THROW(kmeans(y, 501, 1), std::invalid_argument);
}

// --- Policy gradients on a linear-Gaussian toy ----------------------------
//
// One-step episodes: features phi ~ N(0, I_3), action u ~ N(theta^T phi,
// sigma^2), reward R = -(u - theta*^T phi)^2. Then J(theta) = -|theta -
// theta*|^2 - sigma^2, grad J = -2 (theta - theta*), the Fisher matrix is
// I / sigma^2 and the natural gradient F^-1 grad J = -2 sigma^2 (theta -
// theta*).
struct Toy {
  Eigen::Vector3d theta{0.3, -0.2, 0.5}, target{-0.1, 0.4, 0.2};
  double sigma = 0.5;
  Eigen::MatrixXd eligibility;
  Eigen::VectorXd returns;

  explicit Toy(int m, uint64_t seed) : eligibility(m, 3), returns(m) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n(0, 1);
    for (int i = 0; i < m; ++i) {
      const Eigen::Vector3d phi(n(rng), n(rng), n(rng));
      const double u = theta.dot(phi) + sigma * n(rng);
      eligibility.row(i) =
          ((u - theta.dot(phi)) / (sigma * sigma) * phi).transpose();
      returns[i] = -std::pow(u - target.dot(phi), 2);
    }
  }
};

TEST(PolicyGradient,
     ReinforceMatchesTheAnalyticGradientWithinItsStandardError) {
  const Toy toy(40000, 21);
  const Eigen::Vector3d analytic = -2 * (toy.theta - toy.target);
  for (double baseline : {0.0, -0.7}) {
    const Eigen::VectorXd g =
        reinforce_gradient(toy.eligibility, toy.returns, baseline);
    // Standard error of the mean of the per-episode terms e_i (R_i - b).
    const Eigen::MatrixXd terms =
        toy.eligibility.array().colwise() * (toy.returns.array() - baseline);
    for (int k = 0; k < 3; ++k) {
      const double mean = terms.col(k).mean();
      const double se = std::sqrt((terms.col(k).array() - mean).square().sum() /
                                  (terms.rows() - 1) / terms.rows());
      EXPECT_NEAR(g[k], mean, 1e-12);
      EXPECT_LT(std::fabs(g[k] - analytic[k]), 3.5 * se) << k;
      EXPECT_LT(se, std::fabs(analytic[k]) / 4) << "the test has power";
    }
  }
}

TEST(PolicyGradient, EnacNaturalGradientEqualsTheClosedForm) {
  const Toy toy(40000, 22);
  const Eigen::Vector3d closed =
      -2 * toy.sigma * toy.sigma * (toy.theta - toy.target);
  const double value =
      -(toy.theta - toy.target).squaredNorm() - toy.sigma * toy.sigma;
  const NaturalGradient ls =
      enac_natural_gradient(toy.eligibility, toy.returns);
  // Standard errors of the regression coefficients: s^2 (Psi^T Psi)^-1.
  Eigen::MatrixXd psi(toy.eligibility.rows(), 4);
  psi << toy.eligibility, Eigen::VectorXd::Ones(toy.eligibility.rows());
  Eigen::Vector4d coef;
  coef << ls.w, ls.J;
  const double s2 = (toy.returns - psi * coef).squaredNorm() / (psi.rows() - 4);
  const Eigen::Matrix4d cov = s2 * (psi.transpose() * psi).inverse();
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT(std::fabs(ls.w[k] - closed[k]), 4 * std::sqrt(cov(k, k))) << k;
    EXPECT_LT(std::sqrt(cov(k, k)), std::fabs(closed[k]) / 4);
  }
  EXPECT_LT(std::fabs(ls.J - value), 4 * std::sqrt(cov(3, 3)));
  // Algorithm 3's Fisher-matrix form is the same regression.
  const NaturalGradient f =
      enac_natural_gradient_fisher(toy.eligibility, toy.returns);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(f.w[k], ls.w[k], 1e-9 * (1 + std::fabs(ls.w[k])));
  EXPECT_NEAR(f.J, ls.J, 1e-9 * (1 + std::fabs(ls.J)));
}

// The policies' log-gradients against central differences of log N.
template <typename Policy>
void check_log_gradient(Policy policy, double sigma) {
  const Eigen::Vector3d x(3.0, -1.2, 0.7);
  const Eigen::Vector2d u(0.4, -0.3);
  auto log_pi = [&](const Policy& p) {
    const Eigen::Vector2d d = u - p.mean(x);
    return -d.squaredNorm() / (2 * sigma * sigma);
  };
  typename Policy::Params grad = Policy::Params::Zero();
  policy.add_log_gradient(x, u, sigma, grad);
  for (int i = 0; i < Policy::kParams; ++i) {
    Policy plus = policy, minus = policy;
    plus.theta[i] += 1e-6;
    minus.theta[i] -= 1e-6;
    EXPECT_NEAR(grad[i], (log_pi(plus) - log_pi(minus)) / 2e-6,
                1e-5 * (1 + std::fabs(grad[i])))
        << i;
  }
}

TEST(PolicyGradient, LogGradientsMatchFiniteDifferences) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  PolicyNetwork net;
  for (int i = 0; i < PolicyNetwork::kParams; ++i) net.theta[i] = u(rng);
  check_log_gradient(net, 0.4);
  LinearPolicy lin;
  for (int i = 0; i < LinearPolicy::kParams; ++i) lin.theta[i] = 0.1 * u(rng);
  check_log_gradient(lin, 0.2);
}

// --- Episode environment ---------------------------------------------------

// A simulator whose visual network is one kernel at the standardised origin
// (weight 0.1) and whose haptic networks are constants far from data: one
// kernel each with sigma so large that exp(.) = 1 to 1e-12.
Simulator toy_simulator() {
  Simulator s;
  s.input_mean = Eigen::Vector3d(0, 0, 5);
  s.input_sd = Eigen::Vector3d(40, 40, 2);
  s.rewards = thesis_reward_settings("yaw");
  for (int n = 0; n < kSimulatorNetworks; ++n) {
    Rbfn& r = s.networks[n];
    r.cx = r.cy = r.cz = Eigen::ArrayXd::Zero(1);
    r.weights = Eigen::ArrayXd::Constant(1, n == kVisualNet ? 0.1
                                            : n == kPk1Net  ? 20.0
                                            : n == kPk2Net  ? 30.0
                                                            : 0.0);
    r.sigma = n == kVisualNet ? 1.0 : 1e7;
  }
  return s;
}

TEST(PushEnvironment, QueriesThePushCommandAndWeighsEq536) {
  constexpr double kRad = std::numbers::pi / 180;
  const Eigen::Vector3d x =
      7 * PushEnvironment::direction(Eigen::Vector2d(-30 * kRad, 15 * kRad));
  const Eigen::Vector3d c = PushEnvironment::push_command(x);
  EXPECT_NEAR(c[0], -30, 1e-12);
  EXPECT_NEAR(c[1], 15, 1e-12);
  EXPECT_NEAR(c[2], 7, 1e-12);
  EXPECT_NEAR(x[0], 7 * std::cos(15 * kRad) * std::cos(-30 * kRad), 1e-12);

  const Simulator sim = toy_simulator();
  EpisodeSettings e;
  e.k_haptic = 0.01;
  const PushEnvironment env(sim, e);
  // z = ((-30)/40, 15/40, (7-5)/2): visual = 0.1 exp(-|z|^2 / 2).
  const double z2 = std::pow(-30.0 / 40, 2) + std::pow(15.0 / 40, 2) + 1.0;
  const double rv = 0.1 * std::exp(-z2 / 2);
  // R_H with pk = [20, 30, pk4' = 0], yaw pK' = [20, 10, 0], w = [20, 20, 10].
  const double rh = -1.0;
  const StepReward s = env.step_reward(x);
  EXPECT_NEAR(s.r_v, rv, 1e-12);
  EXPECT_NEAR(s.r_h, rh, 1e-9);
  const auto at5 = env.reward_at(5, x);
  EXPECT_NEAR(at5[0], std::pow(0.8, 7) * (rv + 0.01 * rh), 1e-9);
  EXPECT_NEAR(at5[1], std::pow(0.8, 7) * rv, 1e-12);
  EpisodeSettings force = e;
  force.haptic_force = true;  // r_stepH = pk1
  EXPECT_NEAR(PushEnvironment(sim, force).step_reward(x).r_h, 20, 1e-9);
  const auto at12 = env.reward_at(12, x);
  EXPECT_NEAR(at12[0], 10 * rv, 1e-12);
  EXPECT_NEAR(at12[1], 10 * rv, 1e-12);
}

TEST(LearningCurve, EpisodesToPlateauOfAKnownCurve) {
  // 0 for 300 episodes, a linear rise to 1 at episode 500, then 1. With the
  // 100-episode window [j - 49, j + 50] the smoothed curve first reaches
  // 0.95 at episode 505 (0.9505; computed with numpy).
  std::vector<double> c(2000);
  for (int j = 1; j <= 2000; ++j)
    c[j - 1] = j <= 300 ? 0.0 : j >= 500 ? 1.0 : (j - 300) / 200.0;
  const PlateauResult r = episodes_to_plateau(c);
  EXPECT_DOUBLE_EQ(r.plateau, 1.0);
  EXPECT_DOUBLE_EQ(r.initial, 0.0);
  ASSERT_TRUE(r.episodes.has_value());
  EXPECT_EQ(*r.episodes, 505);
  EXPECT_FALSE(episodes_to_plateau(std::vector<double>(100, 1.0)).episodes);
}

// --- Simulator and learners on a generated density experiment -------------

const SimulatorTraining& density_training() {
  static const SimulatorTraining t = [] {
    const auto dir = test::generated_session("learn-density",
                                             "density --table-only --seed 5");
    return train_simulator(read_push_table((dir / "pushes.csv").string()), {});
  }();
  return t;
}

TEST(Simulator, FitsTheDensityExperiment) {
  const SimulatorTraining& t = density_training();
  for (int n = 0; n < kSimulatorNetworks; ++n) {
    const Eigen::VectorXd& y = t.data[n].targets;
    const double var = (y.array() - y.mean()).square().mean();
    ASSERT_EQ(t.data[n].targets.size(), 729);
    // The visual and pk1 networks explain most of the variance; pk4 is
    // noise (section 5.2.3), so only its distribution is checked.
    if (n == kVisualNet || n == kPk1Net) {
      EXPECT_LT(t.reports[n].mse, 0.1 * var) << network_name(n);
      EXPECT_LT(t.reports[n].mse_heldout, 0.15 * var) << network_name(n);
    }
  }
  EXPECT_EQ(t.reports[kVisualNet].kernels, 45);
  EXPECT_EQ(t.reports[kPk1Net].kernels, 50);
  EXPECT_EQ(t.reports[kVisualNet].n_heldout, 146);
  const Eigen::VectorXd& pk4 = t.data[kPk4Net].targets;
  EXPECT_NEAR(t.simulator.pk4_mean, pk4.mean(), 1e-9);
  // JSON round trip: the same outputs bit for bit.
  const Simulator back =
      parse_simulator(simulator_json(t.simulator), "simulator.json");
  const SimulatorOutputs a = t.simulator.evaluate(-30, 15, 8),
                         b = back.evaluate(-30, 15, 8);
  EXPECT_EQ(a.r_v, b.r_v);
  EXPECT_EQ(a.pk2, b.pk2);
}

// A given axis replaces the manipulation's V_r' (normalised), and the visual
// network learns V_r . V_r' about it (Eq. 4.3), computed here from the table.
TEST(Simulator, TrainsTheVisualRewardAboutAGivenAxis) {
  const auto dir =
      test::generated_session("learn-density", "density --table-only --seed 5");
  const PushTable table = read_push_table((dir / "pushes.csv").string());
  SimulatorTrainOptions options;
  options.axis = Vec3{0, 3, -4};
  const SimulatorTraining t = train_simulator(table, options);
  EXPECT_EQ(t.simulator.rewards.axis, (Vec3{0, 0.6, -0.8}));
  std::map<long, std::array<double, 3>> vr_by_line;
  for (const PushRow& row : table.rows) {
    if (row.vr) vr_by_line[row.line] = *row.vr;
  }
  const NetworkData& visual = t.data[kVisualNet];
  ASSERT_EQ(visual.targets.size(), 729);
  double thesis_gap = 0;
  for (Eigen::Index i = 0; i < visual.targets.size(); ++i) {
    const auto& vr = vr_by_line.at(visual.lines[i]);
    EXPECT_NEAR(visual.targets[i], 0.6 * vr[1] - 0.8 * vr[2], 1e-12);
    thesis_gap += std::fabs(visual.targets[i] + vr[2]);
  }
  EXPECT_GT(thesis_gap / 729, 1e-3);  // the axis changed the targets
}

// Reward of the mean-action path (no exploration noise) from x_0 = 0.
double path_reward(const PushEnvironment& env,
                   const std::vector<Eigen::Vector3d>& path) {
  double r = 0;
  for (size_t j = 1; j < path.size(); ++j)
    r += env.reward_at(static_cast<int>(j), path[j])[0];
  return r;
}

double mean_of(const std::vector<double>& v, size_t from, size_t to) {
  double s = 0;
  for (size_t i = from; i < to; ++i) s += v[i];
  return s / static_cast<double>(to - from);
}

TEST(Learners, BothImproveTheEpisodeReward) {
  const SimulatorTraining& t = density_training();
  std::vector<Eigen::Vector3d> straight;  // eNAC's start: theta = 0
  for (int k = 0; k <= 12; ++k) straight.emplace_back(k, 0, 0);
  for (double k_haptic : {0.0, 0.01}) {
    EpisodeSettings e;
    e.k_haptic = k_haptic;
    const PushEnvironment env(t.simulator, e);
    double reinforce_gain = 0, enac_gain = 0, enac_path_gain = 0;
    for (uint64_t seed : {1u, 2u, 3u, 4u}) {
      const LearningRun r = run_reinforce(env, {}, seed);
      ASSERT_EQ(r.reward.size(), 2000u);
      reinforce_gain +=
          (mean_of(r.reward, 1800, 2000) - mean_of(r.reward, 0, 100)) / 4;
      // The learned mean path beats the straight push.
      EXPECT_GT(path_reward(env, r.path), path_reward(env, straight))
          << "REINFORCE seed " << seed;
      const LearningRun n = run_enac(env, {}, seed);
      ASSERT_EQ(n.reward.size(), 1000u);
      enac_gain +=
          (mean_of(n.reward, 900, 1000) - mean_of(n.reward, 0, 50)) / 4;
      const double gain = path_reward(env, n.path) - path_reward(env, straight);
      EXPECT_GT(gain, 0) << "eNAC seed " << seed;
      enac_path_gain += gain / 4;
    }
    EXPECT_GT(reinforce_gain, 0.2) << k_haptic;
    EXPECT_GT(enac_gain, 0.05) << k_haptic;
    // The best direction at 10 mm gives about 0.015 rad more than the
    // straight push: the whole possible gain is ~0.2.
    EXPECT_GT(enac_path_gain, 0.04) << k_haptic;
  }
}

// --- CLI -------------------------------------------------------------------

// A simulator trained once and shared by the CLI tests' processes (ctest
// runs each test in its own process, in parallel).
std::filesystem::path trained_dir() {
  return test::shared_dir(
      "shared", "learn-simulator", "density --table-only --seed 5",
      [](const std::filesystem::path& out) {
        const auto session = test::generated_session(
            "learn-density", "density --table-only --seed 5");
        const auto r =
            test::run(test::pushlab() + " simulate train " +
                      q(session / "pushes.csv") + " -q -o " + q(out));
        if (r.exit_code != 0) {
          throw std::runtime_error("simulate train failed: " + r.output);
        }
      });
}

TEST(SimulateCli, TrainWritesEverythingAndEvalFollowsTheJson) {
  const auto dir = trained_dir();
  for (const char* f : {"simulator.json", "rbfn_mse.csv", "provenance.json",
                        "visual_slices.png", "pk2_slices.png", "sequence.png",
                        "visual_cartesian.png", "pk4_distribution.png"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  const std::string mse = test::read_text(dir / "rbfn_mse.csv");
  EXPECT_EQ(
      mse.substr(0, mse.find('\n')),
      "network,units,kernels,sigma,n,mse,n_fit,mse_fit,n_heldout,mse_heldout");
  // Evaluate the networks by hand from the JSON.
  const auto j = nlohmann::json::parse(test::read_text(dir / "simulator.json"));
  const double in[3] = {-30, 15, 8};
  double expected[4];
  for (int n = 0; n < 4; ++n) {
    const auto& net = j["networks"][n];
    const double s = net["sigma"];
    double sum = 0;
    for (size_t k = 0; k < net["weights"].size(); ++k) {
      double d2 = 0;
      for (int d = 0; d < 3; ++d) {
        const double z = (in[d] - j["input_mean"][d].get<double>()) /
                         j["input_sd"][d].get<double>();
        d2 += std::pow(z - net["centres"][k][d].get<double>(), 2);
      }
      sum += net["weights"][k].get<double>() * std::exp(-d2 / (2 * s * s));
    }
    expected[n] = sum;
  }
  const auto r = test::run(test::pushlab() + " simulate eval " +
                           q(dir / "simulator.json") + " -30 15 8");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  double got[4];
  ASSERT_EQ(std::sscanf(r.output.c_str(), "r_v,pk1,pk2,pk4\n%lf,%lf,%lf,%lf",
                        &got[0], &got[1], &got[2], &got[3]),
            4)
      << r.output;
  for (int n = 0; n < 4; ++n)
    EXPECT_NEAR(got[n], expected[n], 1e-8 * (1 + std::fabs(expected[n])));
  // The visual reward at the yaw experiment's best direction is positive.
  EXPECT_GT(got[0], 0.03);
}

TEST(SimulateCli, TrainIsDeterministic) {
  const auto session =
      test::generated_session("learn-density", "density --table-only --seed 5");
  const auto out = test::fresh_dir("learn-cli-simulator-again");
  const auto r = test::run(test::pushlab() + " simulate train " +
                           q(session / "pushes.csv") + " -q -o " + q(out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(test::read_text(out / "simulator.json"),
            test::read_text(trained_dir() / "simulator.json"));
  EXPECT_EQ(test::read_text(out / "rbfn_mse.csv"),
            test::read_text(trained_dir() / "rbfn_mse.csv"));
}

TEST(LearnCli, OutputsAndDeterminismAcrossJobs) {
  const auto sim = trained_dir() / "simulator.json";
  const auto a = test::fresh_dir("learn-cli-j1"),
             b = test::fresh_dir("learn-cli-j2");
  const std::string args =
      " --algo reinforce,enac --rewards visual,visual-haptic "
      "--runs 4 --episodes 200 --rollouts 25 --seed 9 -q";
  const auto ra = test::run(test::pushlab() + " learn " + q(sim) + args +
                            " -j 1 -o " + q(a));
  const auto rb = test::run(test::pushlab() + " learn " + q(sim) + args +
                            " -j 2 -o " + q(b));
  ASSERT_EQ(ra.exit_code, 0) << ra.output;
  ASSERT_EQ(rb.exit_code, 0) << rb.output;
  for (const char* f : {"curves.csv", "summary.csv", "paths.csv"})
    EXPECT_EQ(test::read_text(a / f), test::read_text(b / f)) << f;
  const std::string curves = test::read_text(a / "curves.csv");
  EXPECT_EQ(curves.substr(0, curves.find('\n')),
            "algo,rewards,run,episode,reward,baseline,visual_reward,max_param");
  // 4 cells x 4 runs x 200 episodes + header.
  EXPECT_EQ(std::count(curves.begin(), curves.end(), '\n'), 3201);
  const std::string paths = test::read_text(a / "paths.csv");
  EXPECT_EQ(std::count(paths.begin(), paths.end(), '\n'), 1 + 4 * 4 * 13);
  for (const char* f :
       {"curves_reinforce_visual.png", "traces_enac_visual-haptic.png",
        "paths_enac_visual.png", "learning_speed.png", "provenance.json"})
    EXPECT_TRUE(std::filesystem::exists(a / f)) << f;

  // One combination: exactly the contract's leading columns.
  const auto c = test::fresh_dir("learn-cli-single");
  const auto rc = test::run(test::pushlab() + " learn " + q(sim) +
                            " --runs 2 --episodes 50 -q -o " + q(c));
  ASSERT_EQ(rc.exit_code, 0) << rc.output;
  const std::string single = test::read_text(c / "curves.csv");
  EXPECT_EQ(single.substr(0, single.find('\n')),
            "run,episode,reward,baseline,visual_reward,max_param");
  // REINFORCE's baseline is the running mean of the rewards (Eq. 5.17).
  const auto table = parse_csv(single, "curves.csv");
  double sum = 0;
  for (size_t i = 0; i < 50; ++i) {
    sum += table.number(i, 2);
    EXPECT_NEAR(table.number(i, 3), sum / static_cast<double>(i + 1), 1e-7);
  }
}

TEST(LearnCli, BadInputExits2AndWritesNothing) {
  const auto dir = test::fresh_dir("learn-cli-bad");
  test::write_text(dir / "broken.json", "{\"format\": \"pushlab-simulator\", ");
  const std::string good = test::read_text(trained_dir() / "simulator.json");
  auto without = nlohmann::json::parse(good);
  without.erase("networks");
  test::write_text(dir / "missing.json", without.dump());
  auto short_weights = nlohmann::json::parse(good);
  short_weights["networks"][2]["weights"].erase(0);
  test::write_text(dir / "short.json", short_weights.dump());

  struct Case {
    std::string args, expect;
  } cases[] = {
      {"learn " + q(dir / "broken.json") + " -o OUT", "broken.json"},
      {"learn " + q(dir / "missing.json") + " -o OUT", "networks"},
      {"learn " + q(dir / "short.json") + " -o OUT", "networks[2].weights"},
      {"learn " + q(dir / "nothing.json") + " -o OUT", "nothing.json"},
      {"learn " + q(trained_dir() / "simulator.json") + " --runs 0 -o OUT",
       "runs"},
      {"learn " + q(trained_dir() / "simulator.json") + " --algo sarsa -o OUT",
       "algo"},
      {"learn " + q(trained_dir() / "simulator.json") +
           " --rewards haptic -o OUT",
       "rewards"},
      {"simulate eval " + q(dir / "missing.json") + " 0 0 8", "networks"},
      {"simulate eval " + q(trained_dir() / "simulator.json") + " zero 0 8",
       "theta"},
      {"simulate train " + q(dir / "none.csv") + " -o OUT", "none.csv"},
      {"simulate train " + q(dir / "broken.json") + " --sigma 0 -o OUT",
       "sigma"},
  };
  for (Case& c : cases) {
    const auto out = dir / "out";
    const size_t at = c.args.find("OUT");
    if (at != std::string::npos) c.args.replace(at, 3, q(out));
    const auto r = test::run(test::pushlab() + " " + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.args << "\n"
                                                          << r.output;
    EXPECT_FALSE(std::filesystem::exists(out / "curves.csv")) << c.args;
    EXPECT_FALSE(std::filesystem::exists(out / "simulator.json")) << c.args;
  }
  // A pushes.csv without any visual feature: the visual network cannot train.
  test::write_text(dir / "novisual.csv",
                   "theta_deg,alpha_deg,distance_mm,pk1,pk2,pk4\n0,0,2,1,2,3\n"
                   "15,0,4,2,3,4\n30,0,6,3,4,5\n");
  const auto r = test::run(test::pushlab() + " simulate train " +
                           q(dir / "novisual.csv") + " -o " + q(dir / "out"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("novisual.csv"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("visual"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace pushlab
