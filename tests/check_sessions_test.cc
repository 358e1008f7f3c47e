// pushlab extract + pushlab check on a session of every experiment type at
// the thesis geometry (issue 3's targets), including an image-directory
// session with irregular frame times, an AVI and the ROS layouts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "experiment_sessions.h"
#include "pushlab/io/csv_reader.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

double p95(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? NAN : v[static_cast<size_t>(0.95 * (v.size() - 1) + 0.5)];
}

class ExtractEveryExperiment
    : public ::testing::TestWithParam<test::SessionCase> {};

TEST_P(ExtractEveryExperiment, MeetsTheTargetsAgainstTruth) {
  const test::SessionCase& c = GetParam();
  const fs::path session = test::experiment_session(c);
  const fs::path out = test::fresh_dir("check-" + c.experiment) / "out";
  const test::RunResult e =
      test::run(test::pushlab() + " extract " + test::q(session) + " -q -o " +
                test::q(out));
  ASSERT_EQ(e.exit_code, 0) << e.output;
  const test::RunResult r =
      test::run(test::pushlab() + " check " + test::q(out));
  std::printf("%s\n%s\n", c.experiment.c_str(), r.output.c_str());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("result       PASS"), std::string::npos);
  EXPECT_NE(r.output.find("flips        0 "), std::string::npos);
  // Every frame the generator rendered is read back: none lost in the
  // container (an MP4 edit list once hid the last frame).
  EXPECT_EQ(read_csv((out / "track.csv").string()).rows.size(),
            read_csv((session / "truth" / "frames.csv").string()).rows.size());

  // The same targets, computed here from the two tables.
  const CsvTable got = read_csv((out / "pushes.csv").string());
  const CsvTable truth = read_csv((session / "truth" / "pushes.csv").string());
  ASSERT_EQ(got.rows.size(), truth.rows.size());
  ASSERT_EQ(got.rows.size(), 3u);
  std::vector<double> delta, trans, vr;
  for (size_t i = 0; i < got.rows.size(); ++i) {
    auto err = [&](const char* col) {
      return std::abs(got.number(i, got.require_column(col)) -
                      truth.number(i, truth.require_column(col)));
    };
    delta.push_back(err("delta_deg"));
    trans.push_back(err("trans_mm"));
    double d2 = 0;
    for (const char* col : {"vr_x", "vr_y", "vr_z"}) {
      const double d = err(col);
      d2 += d * d;
    }
    vr.push_back(std::sqrt(d2) * 180 / M_PI);
  }
  EXPECT_LE(p95(delta), 0.1) << c.experiment;
  EXPECT_LE(p95(trans), 0.3) << c.experiment;
  EXPECT_LE(p95(vr), 1.0) << c.experiment;
}

INSTANTIATE_TEST_SUITE_P(Sessions, ExtractEveryExperiment,
                         ::testing::ValuesIn(test::every_experiment()),
                         [](const auto& info) {
                           return test::case_name(info.param);
                         });

}  // namespace
}  // namespace pushlab
