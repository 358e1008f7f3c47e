// The disturbance detector of pushlab robustness (issue 16, docs/methods.md
// section 8) on hand-made signals: a step and a pulse at known instants are
// found within one grid step with the offset, recovery and grasp the test
// computes by hand; noise alone, and a tracking jump of the attitude that no
// finger feels, give none; inside a push, the repeats' course is not a
// disturbance but one repeat's pulse is. Then the command on a hand-made
// extract directory.

#include "pushlab/features/disturbances.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pushlab/io/csv_reader.h"
#include "pushlab/io/input_error.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

using test::q;

constexpr double kStep = 1.0 / kSeriesRate;  // one grid step, s

// th and ff PDC, then the attitude.
SeriesChannels channels() {
  SeriesChannels c;
  c.names = {"th_pdc", "ff_pdc", "yaw_deg", "pitch_deg", "roll_deg"};
  c.fingers = {"th", "ff"};
  c.attitude = 2;
  return c;
}
const std::vector<std::string> kRoles{"other", "push"};

// Channel noise of a BioTac (counts) and of a tracked attitude (deg).
const double kNoise[5] = {0.5, 0.5, 0.01, 0.05, 0.05};

// A flat stretch of `seconds` from t = 0 with white noise: what the
// session's rest looks like.
ResidualSegment flat_segment(double seconds, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  ResidualSegment s;
  const long n = std::lround(seconds * kSeriesRate);
  s.measured.values.resize(5);
  for (long k = 0; k < n; ++k) {
    s.measured.grid.push_back(k);
    for (int c = 0; c < 5; ++c)
      s.measured.values[c].push_back((c < 2 ? 2000.0 : 0.0) +
                                     kNoise[c] * normal(rng));
  }
  return s;
}

// Adds `amount` to channel c from t0 to t1 (a rectangle; a step to the end
// with t1 = infinity).
void add(ResidualSegment& s, size_t c, double t0, double t1, double amount) {
  for (size_t k = 0; k < s.measured.grid.size(); ++k) {
    const double t = s.time(k);
    if (t >= t0 && t < t1) *s.measured.values[c][k] += amount;
  }
}

TEST(Disturbances, AStepOfASupportFingerIsFoundWithinOneGridStep) {
  ResidualSegment s = flat_segment(20, 1);
  add(s, 0, 7.013, INFINITY, -20);  // th loses 20 counts for good
  const DisturbanceReport r = find_disturbances(channels(), kRoles, {s});
  ASSERT_EQ(r.disturbances.size(), 1u);
  const Disturbance& d = r.disturbances[0];
  EXPECT_NEAR(d.t, 7.013, kStep);
  EXPECT_FALSE(d.push_id);
  EXPECT_EQ(d.fingers, std::vector<std::string>{"th"});
  EXPECT_NEAR(*d.peak[0], -20, 4 * kNoise[0]);
  EXPECT_NEAR(*d.offset[0], -20, 4 * kNoise[0]);
  EXPECT_NEAR(*d.offset[1], 0, 4 * kNoise[1]);
  EXPECT_FALSE(d.recovery_s);  // it never comes back
  // The attitude stayed, but a support finger presses 20 counts less.
  EXPECT_LT(*d.offset_attitude_deg, 0.1);
  EXPECT_EQ(d.held, std::optional<bool>(false));
}

TEST(Disturbances, APulseIsFoundWithItsPeakRecoveryAndAHeldGrasp) {
  ResidualSegment s = flat_segment(20, 2);
  // A 0.4 s poke: the push finger loses 30 counts, the object turns 2 deg.
  add(s, 1, 12.41, 12.81, -30);
  add(s, 2, 12.41, 12.81, 2.0);
  const DisturbanceReport r = find_disturbances(channels(), kRoles, {s});
  ASSERT_EQ(r.disturbances.size(), 1u);
  const Disturbance& d = r.disturbances[0];
  EXPECT_NEAR(d.t, 12.41, kStep);
  EXPECT_EQ(d.fingers, std::vector<std::string>{"ff"});
  EXPECT_NEAR(*d.peak[1], -30, 4 * kNoise[1]);
  EXPECT_NEAR(*d.peak[2], 2.0, 4 * kNoise[2]);
  EXPECT_NEAR(*d.peak_attitude_deg, 2.0, 0.2);
  // Back at 12.81 s, 0.4 s after the onset.
  ASSERT_TRUE(d.recovery_s);
  EXPECT_NEAR(*d.recovery_s, 0.4, 2 * kStep);
  EXPECT_NEAR(*d.offset[1], 0, 4 * kNoise[1]);
  EXPECT_LT(*d.offset_attitude_deg, 0.2);
  EXPECT_EQ(d.held, std::optional<bool>(true));
}

TEST(Disturbances, TwoPokesApartAreTwoDisturbances) {
  ResidualSegment s = flat_segment(20, 3);
  add(s, 0, 4.0, 4.3, 25);
  add(s, 0, 11.5, 11.8, 25);
  const DisturbanceReport r = find_disturbances(channels(), kRoles, {s});
  ASSERT_EQ(r.disturbances.size(), 2u);
  EXPECT_NEAR(r.disturbances[0].t, 4.0, kStep);
  EXPECT_NEAR(r.disturbances[1].t, 11.5, kStep);
}

TEST(Disturbances, NoiseAloneGivesNone) {
  for (uint64_t seed = 10; seed < 15; ++seed) {
    const ResidualSegment s = flat_segment(200, seed);
    const DisturbanceReport r = find_disturbances(channels(), kRoles, {s});
    EXPECT_TRUE(r.disturbances.empty()) << "seed " << seed;
    // The thresholds come from the noise: 8 sd of the rate over 2h = 0.2 s,
    // sd(rate) = sqrt(2) sd / 0.2 (within the spread of a robust estimate).
    const double rate_sd = std::sqrt(2.0) * kNoise[0] / 0.2;
    EXPECT_NEAR(*r.noise[0].rate_sd, rate_sd, 0.1 * rate_sd);
    EXPECT_NEAR(*r.noise[0].threshold, 8 * *r.noise[0].rate_sd, 1e-9);
  }
}

TEST(Disturbances, AnAttitudeJumpNoFingerFeltIsNotADisturbance) {
  ResidualSegment s = flat_segment(30, 4);
  add(s, 3, 15.0, 15.3, 3.0);  // the tag's tilt jumps by 3 deg for 0.3 s
  const DisturbanceReport r = find_disturbances(channels(), kRoles, {s});
  EXPECT_TRUE(r.disturbances.empty());
  ASSERT_FALSE(r.attitude_only.empty());
  EXPECT_EQ(r.attitude_only.front().channel, "pitch_deg");
  EXPECT_NEAR(r.attitude_only.front().t, 15.0, 0.1 + kStep);
}

// Four repeats of one push: a rise and fall of 40 counts and -5 deg with
// 3 % amplitude differences, each on its own noise; t_rel -1 .. 7.5 s.
std::vector<ResidualSegment> repeated_pushes(double poke_rel) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<std::vector<GridCurve>> curves(4);
  std::vector<long> grid;
  for (long k = -50; k < 375; ++k) grid.push_back(k);
  for (int p = 0; p < 4; ++p) {
    const double gain = 1.0 + 0.03 * (p - 1.5);
    curves[p].resize(5);
    for (long k : grid) {
      const double t = static_cast<double>(k) / kSeriesRate;
      const double s =
          std::pow(std::sin(M_PI * std::clamp(t, 0.0, 6.0) / 6), 2);
      const double shape[5] = {40 * s, 30 * s, -5 * s, 0.5 * s, 0.2 * s};
      for (int c = 0; c < 5; ++c) {
        double v = gain * shape[c] + kNoise[c] * normal(rng);
        if (p == 2 && c == 1 && t >= poke_rel && t < poke_rel + 0.4) v += 25;
        curves[p][c].push_back(v);
      }
    }
  }
  std::vector<ResidualSegment> segments;
  for (int p = 0; p < 4; ++p) {
    ResidualSegment s;
    s.push_id = p;
    s.t0 = 10.0 * (p + 1);
    s.measured.grid = grid;
    s.measured.values = curves[p];
    s.repeats = curves;
    // The others' pointwise median (for four repeats, three others).
    s.expected.resize(5);
    for (int c = 0; c < 5; ++c) {
      for (size_t k = 0; k < grid.size(); ++k) {
        std::vector<double> v;
        for (int o = 0; o < 4; ++o) {
          if (o != p) v.push_back(*curves[o][c][k]);
        }
        std::sort(v.begin(), v.end());
        s.expected[c].push_back(v[1]);
      }
    }
    segments.push_back(std::move(s));
  }
  return segments;
}

TEST(Disturbances, InsideAPushTheRepeatsCourseIsExpected) {
  const auto segments = repeated_pushes(INFINITY);
  const DisturbanceReport r = find_disturbances(channels(), kRoles, segments);
  EXPECT_TRUE(r.disturbances.empty());
}

TEST(Disturbances, InsideAPushOneRepeatsPulseIsItsDisturbance) {
  const auto segments = repeated_pushes(3.0);
  const DisturbanceReport r = find_disturbances(channels(), kRoles, segments);
  ASSERT_EQ(r.disturbances.size(), 1u);
  const Disturbance& d = r.disturbances[0];
  EXPECT_EQ(d.push_id, std::optional<long long>(2));
  EXPECT_NEAR(d.t, 30.0 + 3.0, kStep);
  EXPECT_EQ(d.fingers, std::vector<std::string>{"ff"});
  EXPECT_NEAR(*d.peak[1], 25, 2.0);
  ASSERT_TRUE(d.recovery_s);
  EXPECT_NEAR(*d.recovery_s, 0.4, 2 * kStep);
}

TEST(Disturbances, SettingsOutOfRangeNameTheirField) {
  DisturbanceSettings s;
  s.threshold_sd = 0;
  try {
    find_disturbances(channels(), kRoles, {}, s);
    FAIL();
  } catch (const SettingError& e) {
    EXPECT_EQ(e.fields().front(), "threshold_sd");
  }
}

// --- pushlab robustness on a hand-made extract directory -----------------

// Three pushes at 6, 16, 26 s of a rise and fall of the PDC and the yaw,
// with `pokes` a poke at 2.5 s (no push) and one 3 s into push 2; with
// `repeats` the three are one command, else three.
fs::path robustness_dir(const std::string& name, bool pokes,
                        bool repeats = true) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double starts[3] = {6, 16, 26};
  auto course = [&](double t) {
    for (double s : starts) {
      const double u = t - s;
      if (u >= 0 && u <= 6) return std::pow(std::sin(M_PI * u / 6), 2);
    }
    return 0.0;
  };
  auto poke = [&](double t) {
    if (!pokes) return 0.0;
    return (t >= 2.5 && t < 2.8) || (t >= 29.0 && t < 29.4) ? 1.0 : 0.0;
  };
  const long n = 40 * 50;
  std::vector<std::array<double, 6>> raw(n);  // th ff rf yaw pitch roll
  for (long k = 0; k < n; ++k) {
    const double t = k / 50.0, c = course(t), p = poke(t);
    raw[k] = {2000 + 40 * c + 30 * p + 0.5 * normal(rng),
              1900 + 30 * c - 35 * p + 0.5 * normal(rng),
              1950 + 10 * c + 20 * p + 0.5 * normal(rng),
              -5 * c + 2.5 * p + 0.01 * normal(rng),
              0.05 * normal(rng),
              0.05 * normal(rng)};
  }
  auto row = [&](long k, const std::array<double, 6>& minus) {
    std::string r;
    for (int c = 0; c < 6; ++c) r += "," + std::to_string(raw[k][c] - minus[c]);
    return r;
  };
  std::string signals = "t,th_pdc,ff_pdc,rf_pdc,yaw_deg,pitch_deg,roll_deg\n";
  for (long k = 0; k < n; ++k)
    signals += std::to_string(k / 50.0) + row(k, {}) + "\n";
  std::string series =
      "push_id,t_rel,th_pdc,ff_pdc,rf_pdc,yaw_deg,pitch_deg,"
      "roll_deg\n";
  std::string pushes =
      "session,push_id,sequence,theta_deg,alpha_deg,"
      "distance_mm,t_start\n";
  std::string fingers = "session,push_id,finger,role,pdc_peak\n";
  for (int p = 0; p < 3; ++p) {
    const long k0 = std::lround(starts[p] * 50);
    std::array<double, 6> base = raw[k0 - 1];
    for (int c = 3; c < 6; ++c) base[c] = 0;
    for (long k = -50; k <= 450 && k0 + k < n; ++k)
      series += std::to_string(p) + "," + std::to_string(k / 50.0) +
                row(k0 + k, base) + "\n";
    pushes += "hand," + std::to_string(p) + ",0," +
              std::to_string(repeats ? -30 : -30 + 15 * p) + ",15,8," +
              std::to_string(starts[p]) + "\n";
    for (const char* f : {"th", "ff", "rf"})
      fingers += "hand," + std::to_string(p) + "," + f + "," +
                 (std::string(f) == "ff" ? "push" : "other") + ",30\n";
  }
  const fs::path dir = test::fresh_dir(name);
  test::write_text(dir / "signals.csv", signals);
  test::write_text(dir / "series.csv", series);
  test::write_text(dir / "pushes.csv", pushes);
  test::write_text(dir / "fingers.csv", fingers);
  return dir;
}

test::RunResult robustness(const fs::path& dir, const fs::path& out) {
  return test::run(test::pushlab() + " robustness " + q(dir) + " -o " + q(out));
}

TEST(RobustnessCommand, FindsTheGraspAndThePushPoke) {
  const fs::path dir = robustness_dir("robust-cmd", true);
  const fs::path out = test::fresh_dir("robust-cmd-out");
  const auto r = robustness(dir, out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const CsvTable t = read_csv((out / "disturbances.csv").string());
  ASSERT_EQ(t.rows.size(), 2u) << r.output;
  EXPECT_NEAR(t.number(0, t.require_column("t")), 2.5, kStep);
  EXPECT_EQ(t.rows[0][t.require_column("kind")], "grasp");
  EXPECT_EQ(t.rows[0][t.require_column("push_id")], "");
  EXPECT_EQ(t.rows[0][t.require_column("fingers")], "th ff rf");
  EXPECT_NEAR(t.number(0, t.require_column("peak_yaw_deg")), 2.5, 0.1);
  EXPECT_NEAR(t.number(0, t.require_column("recovery_s")), 0.3, 2 * kStep);
  EXPECT_EQ(t.rows[0][t.require_column("held")], "1");
  EXPECT_NEAR(t.number(1, t.require_column("t")), 29.0, kStep);
  EXPECT_EQ(t.rows[1][t.require_column("kind")], "push");
  EXPECT_EQ(t.rows[1][t.require_column("push_id")], "2");
  EXPECT_NEAR(t.number(1, t.require_column("ff_pdc_peak")), -35, 2);
  for (const char* png :
       {"robustness.png", "disturbance_1.png", "disturbance_2.png"})
    EXPECT_GT(fs::file_size(out / png), 10000u) << png;
  // Same inputs, same bytes.
  const fs::path again = test::fresh_dir("robust-cmd-again");
  ASSERT_EQ(robustness(dir, again).exit_code, 0);
  for (const char* csv : {"disturbances.csv", "thresholds.csv"})
    EXPECT_EQ(test::read_text(out / csv), test::read_text(again / csv)) << csv;
}

TEST(RobustnessCommand, NoPokeWritesTheHeaderOnlyAndSaysSo) {
  const fs::path dir = robustness_dir("robust-none", false);
  const fs::path out = test::fresh_dir("robust-none-out");
  const auto r = robustness(dir, out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("no disturbance found"), std::string::npos)
      << r.output;
  const CsvTable t = read_csv((out / "disturbances.csv").string());
  EXPECT_TRUE(t.rows.empty());
  EXPECT_EQ(t.header.front(), "t");
  EXPECT_TRUE(fs::exists(out / "robustness.png"));
}

TEST(RobustnessCommand, WithoutRepeatsEachPushIsItsOwnSmoothCourse) {
  for (const bool pokes : {true, false}) {
    const fs::path dir = robustness_dir("robust-single", pokes, false);
    const fs::path out = test::fresh_dir("robust-single-out");
    const auto r = robustness(dir, out);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const CsvTable t = read_csv((out / "disturbances.csv").string());
    ASSERT_EQ(t.rows.size(), pokes ? 2u : 0u) << pokes;
    if (!pokes) continue;
    EXPECT_NEAR(t.number(0, 0), 2.5, kStep);
    EXPECT_NEAR(t.number(1, 0), 29.0, kStep);
    EXPECT_EQ(t.rows[1][t.require_column("push_id")], "2");
  }
}

TEST(RobustnessCommand, AMissingSignalsCsvIsExit2NamingIt) {
  const fs::path dir = robustness_dir("robust-missing", false);
  fs::remove(dir / "signals.csv");
  const auto r = robustness(dir, test::fresh_dir("robust-missing-out"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find((dir / "signals.csv").string()), std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace pushlab
