// pushlab covariance: the covariance diagram over all pushes and per
// manipulation sequence (Fig. 4.15), checked against Pearson r computed here.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "pushlab/io/csv_reader.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

// Pearson r of two columns over the rows (of one sequence, or all: -1).
double pearson(const CsvTable& t, const char* a, const char* b, long sequence) {
  const int ca = t.require_column(a), cb = t.require_column(b);
  const int cs = t.require_column("sequence");
  std::vector<double> x, y;
  for (size_t r = 0; r < t.rows.size(); ++r) {
    if (sequence >= 0 && t.number(r, cs) != sequence) continue;
    const auto va = t.optional_number(r, ca), vb = t.optional_number(r, cb);
    if (va && vb) x.push_back(*va), y.push_back(*vb);
  }
  double mx = 0, my = 0;
  for (size_t i = 0; i < x.size(); ++i) mx += x[i], my += y[i];
  mx /= x.size(), my /= y.size();
  double sxy = 0, sxx = 0, syy = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  return sxy / std::sqrt(sxx * syy);
}

// correlation.csv's cell (row variable, column variable).
double cell(const fs::path& file, const std::string& row,
            const std::string& column) {
  const CsvTable t = read_csv(file.string());
  const int c = t.require_column(column), v = t.require_column("variable");
  for (size_t r = 0; r < t.rows.size(); ++r) {
    if (t.rows[r][v] == row) return t.number(r, c);
  }
  ADD_FAILURE() << row << " not in " << file;
  return NAN;
}

TEST(CovarianceCommand, AllPushesAndEachSequenceMatchPearsonR) {
  const fs::path session = test::generated_session(
      "covariance-md", "multi-distance --table-only --seed 3");
  const fs::path out = test::fresh_dir("covariance-md") / "out";
  const test::RunResult r = test::run(test::pushlab() + " covariance " +
                                      test::q(session / "pushes.csv") +
                                      " --manipulation yaw -o " + test::q(out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const CsvTable pushes = read_csv((session / "pushes.csv").string());
  for (long sequence : {-1L, 0L, 1L, 2L}) {
    SCOPED_TRACE(sequence);
    const fs::path dir =
        sequence < 0 ? out : out / ("sequence_" + std::to_string(sequence));
    ASSERT_TRUE(fs::exists(dir / "covariance.png"));
    for (const auto& [a, b] :
         {std::pair<const char*, const char*>{"distance_mm", "delta_deg"},
          {"pk1", "pk4"},
          {"distance_mm", "vr_x"}}) {
      EXPECT_NEAR(cell(dir / "correlation.csv", a, b),
                  pearson(pushes, a, b, sequence), 1e-8)
          << a << " " << b;
    }
  }
  EXPECT_FALSE(fs::exists(out / "sequence_3"));
  // delta_deg = V_r . V_r' with V_r' = -z for yaw: by construction with vr_z.
  const CsvTable corr = read_csv((out / "correlation.csv").string());
  const int flag = corr.require_column("by_construction");
  for (size_t row = 0; row < corr.rows.size(); ++row) {
    if (corr.rows[row][0] == "delta_deg") {
      EXPECT_EQ(corr.rows[row][flag], "vr_z");
    }
  }
}

TEST(CovarianceCommand, WithoutAnAxisOrOnAnEmptyTableIsExit2) {
  const fs::path dir = test::fresh_dir("covariance-bad");
  test::write_text(dir / "empty.csv", "theta_deg,alpha_deg,distance_mm\n");
  test::RunResult r =
      test::run(test::pushlab() + " covariance " + test::q(dir / "empty.csv") +
                " -o " + test::q(dir / "out"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--manipulation yaw|pitch or --axis"),
            std::string::npos)
      << r.output;
  r = test::run(test::pushlab() + " covariance " + test::q(dir / "empty.csv") +
                " --axis 0,0,-1 -o " + test::q(dir / "out"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("empty.csv: no pushes"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
}  // namespace pushlab
