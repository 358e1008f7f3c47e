// pushlab repeatability and robustness on generated sessions (issue 16):
// synth -> extract -> the analysis, against truth/. The per-direction
// means and sds of the extracted features agree with those of
// truth/pushes.csv computed here within the extraction's tolerances (those
// of pushlab check); every poke of truth/disturbances.csv is found within
// 0.1 s, and a session without pokes gives none.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "pushlab/io/csv_reader.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

using test::q;

// Short sessions at the thesis's timing (duration scale 1), where pk1..pk3
// are as precise as check's tolerances ask. The repeatability session is
// compared with truth within those tolerances, which hold at the thesis
// geometry (640x480; at 320x240 and 480x360 this seed's trans_mm and V_r
// miss them); twelve pushes are two directions: (-15, 0) 8 mm ten times,
// (-30, 0) 4 mm twice. The robustness session only needs the times.
fs::path repeatability_session() {
  return test::generated_session(
      "analyses-repeatability", "repeatability --pushes 12 --fps 10 --seed 31");
}
fs::path robustness_session() {
  return test::generated_session(
      "analyses-robustness",
      "robustness --pushes 3 --resolution 320x240 --fps 10 --seed 32");
}

// extract's output of a session, made once and shared.
fs::path extracted(const fs::path& session, const std::string& name) {
  return test::shared_dir(
             "extracts", name, session.string(),
             [&](const fs::path& dir) {
               const auto r =
                   test::run(test::pushlab() + " extract " + q(session) +
                             " -q -o " + q(dir / "out"));
               if (r.exit_code != 0)
                 throw std::runtime_error("extract failed: " + r.output);
             }) /
         "out";
}

// A feature's extraction tolerance for one push (cli/check_command.cc):
// pk1..pk3 0.5 counts/s + 2 % of the value, pk4 2 counts, V_r 1 deg per
// component, delta 0.1 deg, trans 0.3 mm.
double tolerance(const std::string& feature, double truth) {
  if (feature == "pk4") return 2.0;
  if (feature.rfind("pk", 0) == 0) return 0.5 + 0.02 * std::fabs(truth);
  if (feature.rfind("vr_", 0) == 0) return 1.0 * M_PI / 180;
  if (feature == "delta_deg") return 0.1;
  return 0.3;  // trans_mm
}

struct Truth {
  std::vector<double> values;
  double max_tolerance = 0;
};

// truth/pushes.csv's features per command "theta/alpha/distance" of the
// session's pushes.csv.
std::map<std::string, std::map<std::string, Truth>> truth_by_command(
    const fs::path& session) {
  const CsvTable log = read_csv((session / "pushes.csv").string());
  const CsvTable truth = read_csv((session / "truth" / "pushes.csv").string());
  std::map<long long, std::string> command;
  for (size_t r = 0; r < log.rows.size(); ++r) {
    const auto& row = log.rows[r];
    command[log.integer(r, log.require_column("push_id"))] =
        row[log.require_column("theta_deg")] + "/" +
        row[log.require_column("alpha_deg")] + "/" +
        row[log.require_column("distance_mm")];
  }
  std::map<std::string, std::map<std::string, Truth>> out;
  for (size_t r = 0; r < truth.rows.size(); ++r) {
    const std::string& c =
        command.at(truth.integer(r, truth.require_column("push_id")));
    for (const char* f : {"pk1", "pk2", "pk3", "pk4", "vr_x", "vr_y", "vr_z",
                          "delta_deg", "trans_mm"}) {
      Truth& t = out[c][f];
      t.values.push_back(truth.number(r, truth.require_column(f)));
      t.max_tolerance =
          std::max(t.max_tolerance, tolerance(f, t.values.back()));
    }
  }
  return out;
}

double mean_of(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

double sd_of(const std::vector<double>& v) {
  const double m = mean_of(v);
  double ss = 0;
  for (double x : v) ss += (x - m) * (x - m);
  return std::sqrt(ss / static_cast<double>(v.size() - 1));
}

TEST(AnalysesSessions, RepeatabilityAgreesWithTruthPerDirection) {
  const fs::path session = repeatability_session();
  const fs::path out = test::fresh_dir("analyses-repeatability-out");
  const auto r =
      test::run(test::pushlab() + " repeatability " +
                q(extracted(session, "repeatability")) + " -o " + q(out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto truth = truth_by_command(session);
  ASSERT_EQ(truth.size(), 2u);
  const CsvTable t = read_csv((out / "repeatability.csv").string());
  ASSERT_EQ(t.rows.size(), 2u * 9u);
  for (size_t i = 0; i < t.rows.size(); ++i) {
    const auto& row = t.rows[i];
    const std::string command = row[0] + "/" + row[1] + "/" + row[2];
    const std::string feature = row[4];
    const Truth& expected = truth.at(command).at(feature);
    const double n = static_cast<double>(expected.values.size());
    SCOPED_TRACE(command + " " + feature);
    EXPECT_EQ(t.integer(i, t.require_column("n")),
              static_cast<long long>(expected.values.size()));
    // Each push within its tolerance e: the mean within max |e|, the sd
    // (a norm of the centred values over sqrt(n - 1)) within
    // sqrt(n / (n - 1)) max |e|.
    EXPECT_NEAR(t.number(i, t.require_column("mean")), mean_of(expected.values),
                expected.max_tolerance);
    EXPECT_NEAR(t.number(i, t.require_column("sd")), sd_of(expected.values),
                std::sqrt(n / (n - 1)) * expected.max_tolerance);
  }
  for (const char* png : {"repeats_-15_0_8.png", "repeats_-30_0_4.png"})
    EXPECT_TRUE(fs::exists(out / png)) << png << "\n" << r.output;
}

TEST(AnalysesSessions, RobustnessFindsEveryPokeWithinATenthOfASecond) {
  const fs::path session = robustness_session();
  const CsvTable truth =
      read_csv((session / "truth" / "disturbances.csv").string());
  // The grasp poke and the one 3 s into push 2 (protocol, section 4.7).
  ASSERT_EQ(truth.rows.size(), 2u);
  const fs::path out = test::fresh_dir("analyses-robustness-out");
  const auto r =
      test::run(test::pushlab() + " robustness " +
                q(extracted(session, "robustness")) + " -o " + q(out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::printf("%s\n", r.output.c_str());
  const CsvTable found = read_csv((out / "disturbances.csv").string());
  ASSERT_EQ(found.rows.size(), truth.rows.size()) << r.output;
  for (size_t i = 0; i < truth.rows.size(); ++i) {
    SCOPED_TRACE("poke " + std::to_string(i));
    EXPECT_NEAR(found.number(i, 0), truth.number(i, 0), 0.1);
    EXPECT_EQ(found.rows[i][1], truth.rows[i][1]);  // kind
    EXPECT_EQ(found.rows[i][2], truth.rows[i][2]);  // push_id
  }
  // The grasp poke passes (Fig. 4.37: the object comes back); thumb, index
  // and ring feel it (Fig. 4.36).
  EXPECT_EQ(found.rows[0][found.require_column("held")], "1");
  EXPECT_EQ(found.rows[0][found.require_column("fingers")], "th ff rf");
  for (const char* png :
       {"robustness.png", "disturbance_1.png", "disturbance_2.png"})
    EXPECT_TRUE(fs::exists(out / png)) << png;
}

TEST(AnalysesSessions, ASessionWithoutPokesGivesNone) {
  const fs::path session = repeatability_session();
  EXPECT_TRUE(
      read_csv((session / "truth" / "disturbances.csv").string()).rows.empty());
  const fs::path out = test::fresh_dir("analyses-no-poke-out");
  const auto r =
      test::run(test::pushlab() + " robustness " +
                q(extracted(session, "repeatability")) + " -o " + q(out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("no disturbance found"), std::string::npos)
      << r.output;
  EXPECT_TRUE(read_csv((out / "disturbances.csv").string()).rows.empty());
}

}  // namespace
}  // namespace pushlab
