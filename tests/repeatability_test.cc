// pushlab repeatability (issue 16, docs/cli.md, docs/methods.md section 7):
// the spread of the features over each command's repeats on a hand-made
// pushes.csv, against means, sds, CVs and t-intervals computed here by
// closed form; one repeat, missing values, a missing pushes.csv.

#include "pushlab/stats/repeatability.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "pushlab/io/csv_reader.h"
#include "pushlab/io/push_table_reader.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

using test::q;

// t_{0.975} in closed form: 1 dof tan(0.475 pi), 2 dof
// (2p - 1) / sqrt(2 p (1 - p)).
const double kT1 = std::tan(0.475 * M_PI);
const double kT2 = 0.95 / std::sqrt(2 * 0.975 * 0.025);

// Three pushes at (-15, 0, 8) (one with its visual features flagged off),
// two at (-30, 0, 4), one at (90, -15, 4).
const char* kPushes =
    "session,push_id,sequence,theta_deg,alpha_deg,distance_mm,t_start,pk1,pk2,"
    "pk3,pk4,vr_x,vr_y,vr_z,rot_deg,delta_deg,yaw_deg,pitch_deg,roll_deg,"
    "trans_mm,tracked_frac,haptic_ok,visual_ok,slip\n"
    "s,0,0,-15,0,8,2,10,1,-4,5,0.001,0.002,-0.08,4.6,4.5,,,,1.0,1,1,1,0\n"
    "s,1,0,-15,0,8,10,12,3,-5,6,0.002,0.001,-0.09,5.2,5.1,,,,1.2,1,1,1,0\n"
    "s,2,0,-15,0,8,18,14,,-6,7,0.003,0.000,-0.10,9,9,,,,9,0.3,1,0,0\n"
    "s,3,0,-30,0,4,26,4.5,0.2,-2,1,0.001,0.001,-0.03,1.7,1.8,,,,0.5,1,1,1,0\n"
    "s,4,0,-30,0,4,34,5.5,-0.2,-3,3,0.001,0.003,-0.04,2.3,2.2,,,,0.7,1,1,1,0\n"
    "s,5,0,90,-15,4,42,30,-10,-8,12,0.001,-0.05,0.002,2.9,2.8,,,,0.4,1,1,1,"
    "0\n";

// Mean, sample sd and the t-interval half width of the values, by hand.
struct Hand {
  double mean, sd, half;
};
Hand hand(const std::vector<double>& v, double t) {
  double sum = 0;
  for (double x : v) sum += x;
  const double mean = sum / static_cast<double>(v.size());
  double ss = 0;
  for (double x : v) ss += (x - mean) * (x - mean);
  const double sd = std::sqrt(ss / static_cast<double>(v.size() - 1));
  return {mean, sd, t * sd / std::sqrt(static_cast<double>(v.size()))};
}

const FeatureSpread& spread_of(const CommandRepeatability& c,
                               const std::string& feature) {
  for (const FeatureSpread& f : c.spread) {
    if (f.feature == feature) return f;
  }
  throw std::runtime_error("no feature " + feature);
}

void expect_spread(const FeatureSpread& f, const std::vector<double>& values,
                   double t) {
  const Hand h = hand(values, t);
  EXPECT_EQ(f.n, static_cast<long>(values.size())) << f.feature;
  ASSERT_TRUE(f.mean && f.sd && f.ci_low && f.ci_high) << f.feature;
  EXPECT_NEAR(*f.mean, h.mean, 1e-12) << f.feature;
  EXPECT_NEAR(*f.sd, h.sd, 1e-12) << f.feature;
  EXPECT_NEAR(*f.ci_low, h.mean - h.half, 1e-9) << f.feature;
  EXPECT_NEAR(*f.ci_high, h.mean + h.half, 1e-9) << f.feature;
}

PushTable hand_table() {
  return read_push_table(parse_csv(kPushes, "pushes.csv"));
}

TEST(Repeatability, GroupsByCommandInTheOrderOfTheirFirstPush) {
  const auto commands = compute_repeatability(hand_table());
  ASSERT_EQ(commands.size(), 3u);
  EXPECT_EQ(commands[0].theta_deg, -15);
  EXPECT_EQ(commands[0].pushes, 3);
  EXPECT_EQ(commands[1].distance_mm, 4);
  EXPECT_EQ(commands[1].pushes, 2);
  EXPECT_EQ(commands[2].theta_deg, 90);
  EXPECT_EQ(commands[2].pushes, 1);
  EXPECT_EQ(commands[0].rows, (std::vector<size_t>{0, 1, 2}));
}

TEST(Repeatability, MeanSdCvAndTIntervalAgreeWithTheClosedForms) {
  const auto commands = compute_repeatability(hand_table());
  const CommandRepeatability& a = commands[0];
  // pk1 over three pushes: mean 12, sd 2, CV 1/6, 2 dof.
  expect_spread(spread_of(a, "pk1"), {10, 12, 14}, kT2);
  EXPECT_NEAR(*spread_of(a, "pk1").cv, 2.0 / 12.0, 1e-12);
  expect_spread(spread_of(a, "pk3"), {-4, -5, -6}, kT2);
  // CV divides by |mean|.
  EXPECT_NEAR(*spread_of(a, "pk3").cv, 1.0 / 5.0, 1e-12);
  // Missing values are skipped and n says so: pk2 is empty in push 2, the
  // visual features of push 2 are flagged off (visual_ok = 0).
  expect_spread(spread_of(a, "pk2"), {1, 3}, kT1);
  expect_spread(spread_of(a, "delta_deg"), {4.5, 5.1}, kT1);
  expect_spread(spread_of(a, "trans_mm"), {1.0, 1.2}, kT1);
  expect_spread(spread_of(a, "vr_z"), {-0.08, -0.09}, kT1);
  // Two pushes at (-30, 0, 4): 1 dof.
  expect_spread(spread_of(commands[1], "pk1"), {4.5, 5.5}, kT1);
  expect_spread(spread_of(commands[1], "pk4"), {1, 3}, kT1);
}

TEST(Repeatability, CvIsEmptyWhereTheMeanIsBelowTheFeaturesResolution) {
  const auto commands = compute_repeatability(hand_table());
  // pk2 at (-30, 0, 4): mean 0 < 0.5 counts/s; vr_x: 0.0015 rad < 1 deg.
  EXPECT_TRUE(spread_of(commands[1], "pk2").sd);
  EXPECT_FALSE(spread_of(commands[1], "pk2").cv);
  EXPECT_FALSE(spread_of(commands[0], "vr_x").cv);
  // pk4 at (-30, 0, 4): mean 2 is at the resolution (2 counts): a CV.
  EXPECT_NEAR(*spread_of(commands[1], "pk4").cv, std::sqrt(2.0) / 2.0, 1e-12);
}

TEST(Repeatability, OnePushHasAMeanButNoSpread) {
  const auto commands = compute_repeatability(hand_table());
  const FeatureSpread& f = spread_of(commands[2], "pk1");
  EXPECT_EQ(f.n, 1);
  EXPECT_EQ(*f.mean, 30);
  EXPECT_FALSE(f.sd || f.cv || f.ci_low || f.ci_high);
  EXPECT_NE(repeatability_verdict(commands[2]).find("1 push only"),
            std::string::npos);
}

TEST(Repeatability, VerdictNamesTheCvBandOfEachFeature) {
  const auto commands = compute_repeatability(hand_table());
  const std::string v = repeatability_verdict(commands[0]);
  // vr_z CV = 0.00707 / 0.085 = 8.32 %, delta_deg 0.424 / 4.8 = 8.84 %:
  // within 10 %; pk2 CV = 1.41 / 2 = 71 %: does not repeat; vr_x: mean ~0.
  EXPECT_NE(v.find("repeat within CV 10 %: vr_z (8.32 %), delta_deg (8.84 %)"),
            std::string::npos)
      << v;
  EXPECT_NE(v.find("do not repeat (CV > 25 %): pk2"), std::string::npos) << v;
  EXPECT_NE(v.find("mean ~0, no CV: vr_x"), std::string::npos) << v;
}

// The command on a hand-made extract directory.
fs::path extract_dir(const std::string& name, const std::string& pushes) {
  const fs::path dir = test::fresh_dir(name);
  test::write_text(dir / "pushes.csv", pushes);
  return dir;
}

std::map<std::string, std::vector<std::string>> csv_rows(const fs::path& f) {
  const CsvTable t = read_csv(f.string());
  EXPECT_EQ(t.header,
            (std::vector<std::string>{"theta_deg", "alpha_deg", "distance_mm",
                                      "pushes", "feature", "n", "mean", "sd",
                                      "cv", "ci_low", "ci_high"}));
  std::map<std::string, std::vector<std::string>> rows;
  for (const auto& r : t.rows)
    rows[r[0] + "/" + r[1] + "/" + r[2] + "/" + r[4]] = r;
  return rows;
}

test::RunResult repeatability(const fs::path& dir, const fs::path& out) {
  return test::run(test::pushlab() + " repeatability " + q(dir) + " -o " +
                   q(out));
}

TEST(RepeatabilityCommand, WritesTheTidyTableAndTheVerdict) {
  const fs::path dir = extract_dir("repeat-cmd", kPushes);
  const fs::path out = test::fresh_dir("repeat-cmd-out");
  const auto r = repeatability(dir, out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto rows = csv_rows(out / "repeatability.csv");
  EXPECT_EQ(rows.size(), 3u * 9u);  // every command and feature
  const auto& pk1 = rows["-15/0/8/pk1"];
  EXPECT_EQ(pk1[3], "3");
  EXPECT_EQ(pk1[5], "3");
  EXPECT_NEAR(std::stod(pk1[6]), 12, 1e-9);
  EXPECT_NEAR(std::stod(pk1[7]), 2, 1e-9);
  EXPECT_NEAR(std::stod(pk1[8]), 1.0 / 6.0, 1e-9);
  EXPECT_NEAR(std::stod(pk1[9]), 12 - kT2 * 2 / std::sqrt(3.0), 1e-7);
  EXPECT_EQ(rows["-15/0/8/pk2"][5], "2");
  // One push: empty sd, CV and interval.
  const auto& single = rows["90/-15/4/pk1"];
  EXPECT_EQ(single[5], "1");
  EXPECT_EQ(single[6], "30");
  for (int c = 7; c <= 10; ++c) EXPECT_EQ(single[c], "") << c;
  const std::string verdict = test::read_text(out / "verdict.txt");
  EXPECT_NE(verdict.find("1 push only"), std::string::npos) << verdict;
  EXPECT_NE(r.output.find("1 push only"), std::string::npos) << r.output;
  // Without series.csv the figures are left out, and it says so.
  EXPECT_NE(verdict.find("no repeat figures"), std::string::npos) << verdict;
  EXPECT_TRUE(fs::exists(out / "provenance.json"));
}

TEST(RepeatabilityCommand, EveryCommandOnceSaysSoAndCarriesOn) {
  const std::string once =
      "push_id,theta_deg,alpha_deg,distance_mm,pk1\n0,0,0,4,5\n1,15,0,4,6\n";
  const fs::path dir = extract_dir("repeat-once", once);
  const fs::path out = test::fresh_dir("repeat-once-out");
  const auto r = repeatability(dir, out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("one repeat only"), std::string::npos) << r.output;
  EXPECT_NE(test::read_text(out / "verdict.txt").find("one repeat only"),
            std::string::npos);
  const auto rows = csv_rows(out / "repeatability.csv");
  EXPECT_EQ(rows.at("0/0/4/pk1")[7], "");
}

TEST(RepeatabilityCommand, DrawsEachCommandsRepeatsFromSeriesCsv) {
  const fs::path dir = extract_dir("repeat-fig", kPushes);
  std::string fingers =
      "session,push_id,finger,role,pdc_0,pdc_1,pdc_2,pdc_3,"
      "pdc_peak,t_peak\n";
  std::string series =
      "push_id,t_rel,th_pdc,ff_pdc,yaw_deg,pitch_deg,roll_deg\n";
  for (int id = 0; id < 6; ++id) {
    fingers += "s," + std::to_string(id) + ",th,other,0,1,2,0,2,3\n";
    fingers += "s," + std::to_string(id) + ",ff,push,0,1,2,0,2,3\n";
    for (int k = -50; k <= 450; ++k) {
      const double t = k / 50.0;
      const double s = std::sin(M_PI * std::clamp(t, 0.0, 6.0) / 6.0);
      series += std::to_string(id) + "," + std::to_string(t) + "," +
                std::to_string(20 * s) + "," + std::to_string((30 + id) * s) +
                "," + std::to_string(-5 * s) + ",0.1,\n";
    }
  }
  test::write_text(dir / "fingers.csv", fingers);
  test::write_text(dir / "series.csv", series);
  const fs::path out = test::fresh_dir("repeat-fig-out");
  const auto r = repeatability(dir, out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* png :
       {"repeats_-15_0_8.png", "repeats_-30_0_4.png", "repeats_90_-15_4.png"}) {
    EXPECT_GT(fs::file_size(out / png), 10000u) << png;
  }
  // Same inputs, same bytes (the figures aside, which carry no numbers).
  const fs::path again = test::fresh_dir("repeat-fig-again");
  ASSERT_EQ(repeatability(dir, again).exit_code, 0);
  EXPECT_EQ(test::read_text(out / "repeatability.csv"),
            test::read_text(again / "repeatability.csv"));
  EXPECT_EQ(test::read_text(out / "verdict.txt"),
            test::read_text(again / "verdict.txt"));
}

TEST(RepeatabilityCommand, AnExtractDirWithoutPushesCsvIsExit2NamingIt) {
  const fs::path dir = test::fresh_dir("repeat-empty");
  const auto r = repeatability(dir, test::fresh_dir("repeat-empty-out"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find((dir / "pushes.csv").string()), std::string::npos)
      << r.output;
}

TEST(RepeatabilityCommand, ASeriesCsvWithABadHeaderIsExit2NamingIt) {
  const fs::path dir = extract_dir("repeat-bad-series", kPushes);
  test::write_text(dir / "fingers.csv",
                   "session,push_id,finger,role,pdc_peak\ns,0,ff,push,3\n");
  test::write_text(dir / "series.csv", "push_id,t_rel,ff_pdc,yaw_deg\n");
  const auto r = repeatability(dir, test::fresh_dir("repeat-bad-out"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("series.csv"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("pitch_deg"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace pushlab
