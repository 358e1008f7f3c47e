// The readers of extract's series.csv and signals.csv (issue 16, docs/cli.md
// "pushlab extract"): values and missing cells as written, and every break
// of the format an InputError naming the file and line.

#include "pushlab/io/extract_series.h"

#include <gtest/gtest.h>

#include "pushlab/io/input_error.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

fs::path file(const std::string& name, const std::string& text) {
  // One folder per test: ctest runs this file's tests in parallel, and
  // fresh_dir empties the folder.
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path p =
      test::fresh_dir(std::string("extract-series-") + info->name()) / name;
  test::write_text(p, text);
  return p;
}

// The InputError message of reading `text` with `read`.
template <typename Read>
std::string error_of(Read read, const std::string& name,
                     const std::string& text) {
  try {
    read(file(name, text).string());
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

const char* kHeader =
    "push_id,t_rel,th_pdc,ff_pdc,yaw_deg,pitch_deg,roll_deg\n";

TEST(ExtractSeries, ReadsEachPushWithItsGridAndMissingValues) {
  const auto t = read_push_series(
      file("series.csv", std::string(kHeader) +
                             "3,-0.02,1,2,0.5,,0.1\n3,0,1.5,2.5,,,\n"
                             "4,-0.02,7,8,9,10,11\n")
          .string());
  EXPECT_EQ(t.channels.fingers, (std::vector<std::string>{"th", "ff"}));
  EXPECT_EQ(t.channels.attitude, 2u);
  ASSERT_EQ(t.pushes.size(), 2u);
  EXPECT_EQ(t.pushes[0].push_id, 3);
  EXPECT_EQ(t.pushes[0].series.grid, (std::vector<long>{-1, 0}));
  EXPECT_DOUBLE_EQ(*t.pushes[0].series.values[1][1], 2.5);
  EXPECT_FALSE(t.pushes[0].series.values[3][0]);  // pitch empty: missing
  EXPECT_DOUBLE_EQ(t.pushes[1].series.time(0), -0.02);
  EXPECT_EQ(t.find(4), &t.pushes[1]);
  EXPECT_EQ(t.find(5), nullptr);
}

TEST(ExtractSeries, ATimeOffTheGridOrAGapIsAnErrorNamingTheLine) {
  EXPECT_NE(
      error_of(read_push_series, "off.csv",
               std::string(kHeader) + "0,0,1,2,3,4,5\n0,0.03,1,2,3,4,5\n")
          .find("off.csv:3: column 't_rel': expected a time on the 50 Hz"),
      std::string::npos);
  EXPECT_NE(error_of(read_push_series, "gap.csv",
                     std::string(kHeader) + "0,0,1,2,3,4,5\n0,0.04,1,2,3,4,5\n")
                .find("gap.csv:3: column 't_rel': expected 0.02"),
            std::string::npos);
  EXPECT_NE(error_of(read_push_series, "apart.csv",
                     std::string(kHeader) +
                         "0,0,1,2,3,4,5\n1,0,1,2,3,4,5\n0,0.02,1,2,3,4,5\n")
                .find("apart.csv:4: push_id 0 again"),
            std::string::npos);
}

TEST(ExtractSeries, SignalsNeedTheirTimeColumnAndTheThreeAngles) {
  const auto s = read_signal_table(
      file("signals.csv",
           "t,rf_pdc,yaw_deg,pitch_deg,roll_deg\n10,1,2,3,4\n10.02,1,,3,4\n")
          .string());
  EXPECT_EQ(s.channels.fingers, std::vector<std::string>{"rf"});
  EXPECT_EQ(s.series.grid, (std::vector<long>{500, 501}));
  EXPECT_FALSE(s.series.values[1][1]);
  EXPECT_NE(error_of(read_signal_table, "s1.csv",
                     "time,rf_pdc,yaw_deg,pitch_deg,roll_deg\n")
                .find("s1.csv: expected the header to begin with t"),
            std::string::npos);
  EXPECT_NE(error_of(read_signal_table, "s2.csv", "t,rf_pdc,yaw_deg,roll_deg\n")
                .find("expected column 'pitch_deg'"),
            std::string::npos);
  EXPECT_NE(
      error_of(read_signal_table, "s3.csv", "t,yaw_deg,pitch_deg,roll_deg\n")
          .find("expected one <finger>_pdc column or more"),
      std::string::npos);
}

}  // namespace
}  // namespace pushlab
