// Exploration campaigns (lib/learn/exploration, docs/methods.md 10) on a
// simulator whose best direction is known by construction, and the CLI of
// pushlab suggest / explore on bad input.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "pushlab/learn/exploration.h"
#include "pushlab/learn/simulator_json.h"
#include "test_support.h"

namespace pushlab {
namespace {

// R_V a Gaussian bump at (theta, alpha) = (-30, 0), P_l 8; pk1, pk2 at pK'
// and pk4 = 0 everywhere (very wide kernels), so R_H = 0 and R_total =
// 20 R_V (yaw thesis settings): best at (-30, 0), falling with the distance
// from it in standardised units.
Simulator bump_simulator() {
  Simulator s;
  s.input_mean = Eigen::Vector3d(0, 0, 6);
  s.input_sd = Eigen::Vector3d(40, 40, 2);
  s.rewards = thesis_reward_settings("yaw");
  const double z_theta = -30.0 / 40, z_distance = (8.0 - 6) / 2;
  for (int n = 0; n < kSimulatorNetworks; ++n) {
    Rbfn& r = s.networks[n];
    r.cx = Eigen::ArrayXd::Constant(1, n == kVisualNet ? z_theta : 0.0);
    r.cy = Eigen::ArrayXd::Zero(1);
    r.cz = Eigen::ArrayXd::Constant(1, n == kVisualNet ? z_distance : 0.0);
    r.weights = Eigen::ArrayXd::Constant(1, n == kVisualNet ? 0.1
                                            : n == kPk1Net  ? 20.0
                                            : n == kPk2Net  ? 10.0
                                                            : 0.0);
    r.sigma = n == kVisualNet ? 0.5 : 1e7;
  }
  return s;
}

ExploreSettings yaw_grid() {
  ExploreSettings s;
  s.lattice = make_lattice({-60, 60, 15}, {-60, 30, 15}, {8, 8, 0});
  s.rewards = thesis_reward_settings("yaw");
  s.noise = 0;
  s.runs = 1;
  return s;
}

TEST(Exploration, TruthOfAKnownSimulator) {
  const ExploreSettings s = yaw_grid();
  const ExploreTruth t = simulated_truth(bump_simulator(), s);
  EXPECT_EQ(s.lattice.command(t.best), Eigen::Vector3d(-30, 0, 8));
  // At the best: R_V = 0.1 (the kernel's centre), R_H = 0 up to the wide
  // kernels' rounding, R_total = 20 R_V.
  EXPECT_NEAR(t.combined[t.best], 2.0, 1e-9);
  // One cell off in theta: z differs by 15/40, R_V = 0.1 exp(-(15/40)^2 / (2
  // 0.5^2)).
  const size_t off = *s.lattice.find(-15, 0, 8);
  EXPECT_NEAR(t.combined[off], 2.0 * std::exp(-std::pow(15.0 / 40, 2) / 0.5),
              1e-9);
}

TEST(Exploration, ExhaustiveGridFindsWhereTheThesisOrderReachesTheBest) {
  // Noise-free, thesis order (theta outer, alpha inner, both ascending): the
  // first cell within one cell of (-30, 0) is (-45, -15), cell 1 * 7 + 3,
  // push 11; every better cell after it is nearer the best.
  const ExploreSettings s = yaw_grid();
  const Simulator sim = bump_simulator();
  const ExploreTruth t = simulated_truth(sim, s);
  const Campaign c = run_campaign(sim, s, t, ExploreStrategy::kGrid, 0);
  ASSERT_TRUE(c.found_at);
  EXPECT_EQ(*c.found_at, 11);
  EXPECT_EQ(c.pushed.size(), 63u);
  EXPECT_EQ(s.lattice.command(c.believed.back()), Eigen::Vector3d(-30, 0, 8));
  EXPECT_DOUBLE_EQ(c.regret.back(), 0);
  // Before push 11 the believed best is 2 or more cells away.
  EXPECT_GE(s.lattice.cell_distance(c.believed[9], t.best), 2);
}

TEST(Exploration, GpSearchConvergesOnTheKnownSimulator) {
  const ExploreSettings s = yaw_grid();
  const Simulator sim = bump_simulator();
  const ExploreTruth t = simulated_truth(sim, s);
  const Campaign c = run_campaign(sim, s, t, ExploreStrategy::kSuggest, 0);
  ASSERT_TRUE(c.found_at);
  EXPECT_EQ(s.lattice.command(c.believed.back()), Eigen::Vector3d(-30, 0, 8));
  // The same run of the same strategy is the same campaign.
  const Campaign again = run_campaign(sim, s, t, ExploreStrategy::kSuggest, 0);
  EXPECT_EQ(again.pushed, c.pushed);
}

TEST(Exploration, MedianIntervalIsTheBinomialOrderStatistics) {
  // n = 10: P(B <= 1) = 11/1024 <= 0.025 < P(B <= 2) = 56/1024, so l = 2
  // and the interval is [x_(2), x_(9)].
  std::vector<std::optional<int>> found;
  for (int v : {5, 3, 9, 1, 7, 2, 8, 4, 6, 10}) found.push_back(v);
  const FoundSummary f = summarise_found(found);
  EXPECT_EQ(f.runs, 10);
  EXPECT_EQ(f.found, 10);
  EXPECT_DOUBLE_EQ(*f.median, 5.5);
  EXPECT_DOUBLE_EQ(*f.ci_low, 2);
  EXPECT_DOUBLE_EQ(*f.ci_high, 9);
  // Two runs that did not find count as the largest: the upper bound falls
  // on one of them.
  found[0] = std::nullopt;
  found[1] = std::nullopt;
  const FoundSummary g = summarise_found(found);
  EXPECT_EQ(g.found, 8);
  EXPECT_DOUBLE_EQ(*g.median, 7.5);  // of 1 2 4 6 7 8 9 10 inf inf
  EXPECT_DOUBLE_EQ(*g.ci_low, 2);
  EXPECT_FALSE(g.ci_high);
}

std::string write_file(const std::string& name, const std::string& text) {
  const auto path = test::test_tmp() / name;
  std::ofstream(path) << text;
  return path.string();
}

TEST(SuggestCommand, BadInputIsExitTwoWithAMessage) {
  const std::string header =
      "theta_deg,alpha_deg,distance_mm,pk1,pk2,pk4,vr_x,vr_y,vr_z\n";
  const std::string good =
      write_file("suggest_good.csv", header +
                                         "0,0,8,20,10,1,0,0,-0.05\n"
                                         "15,0,8,18,9,2,0,0,-0.04\n");
  const std::string out = (test::fresh_dir("suggest_bad") / "out").string();
  auto run = [&](const std::string& args) {
    return test::run(test::pushlab() + " suggest " + args + " -o " + out +
                     " -q");
  };
  test::RunResult r =
      run(write_file("suggest_empty.csv", header) + " --manipulation yaw");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("no pushes"), std::string::npos) << r.output;
  r = run(write_file("suggest_nohaptic.csv",
                     "theta_deg,alpha_deg,distance_mm\n0,0,8\n") +
          " --manipulation yaw --reward haptic");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("R_H"), std::string::npos) << r.output;
  r = run(good + " --manipulation yaw --theta 0,10,3");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--theta"), std::string::npos) << r.output;
  r = run(good + " --manipulation yaw --alpha 1,2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("MIN,MAX,STEP"), std::string::npos) << r.output;
  r = run(good);  // no settings
  EXPECT_EQ(r.exit_code, 2);
  r = run(good + " --manipulation yaw --theta -60,60,0.1 --alpha -60,60,0.1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("at most"), std::string::npos) << r.output;
  r = run(write_file("suggest_offstep.csv", header +
                                                "0,0,8,20,10,1,0,0,-0.05\n"
                                                "10,0,8,20,10,1,0,0,-0.05\n"
                                                "25,0,8,20,10,1,0,0,-0.05\n") +
          " --manipulation yaw");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("theta_deg"), std::string::npos) << r.output;
  // Nothing half-written, and the good table works.
  EXPECT_FALSE(std::filesystem::exists(out + "/suggest.csv"));
  r = run(good + " --manipulation yaw --theta -30,30,15 --alpha -15,15,15");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(out + "/suggest.png"));
}

TEST(ExploreCommand, BadInputIsExitTwoWithAMessage) {
  const std::string out = (test::fresh_dir("explore_bad") / "out").string();
  auto run = [&](const std::string& args) {
    return test::run(test::pushlab() + " explore " + args + " -o " + out +
                     " -q");
  };
  test::RunResult r = run(write_file("explore_notjson.json", "{ nope"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("not valid JSON"), std::string::npos) << r.output;
  // A simulator without training.mse: the push noise needs it (or
  // --noise 0).
  const std::string sim =
      write_file("explore_sim.json", simulator_json(bump_simulator()));
  r = run(sim + " --runs 2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("training"), std::string::npos) << r.output;
  r = run(sim + " --noise 0 --runs 2 --strategies grid,nonsense");
  EXPECT_EQ(r.exit_code, 2);
  r = run(sim + " --noise 0 --runs 2 --theta 0,10,4");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--theta"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out + "/summary.csv"));
  r = run(sim + " --noise 0 --runs 3 --strategies grid,suggest");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  std::ifstream summary(out + "/summary.csv");
  std::string header, grid;
  std::getline(summary, header);
  std::getline(summary, grid);
  // Noise-free: every run of the grid finds at push 11 (the test above).
  EXPECT_EQ(grid, "grid,3,3,11,,,63,63") << grid;
}

}  // namespace
}  // namespace pushlab
