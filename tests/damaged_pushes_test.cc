// Damaged push logs (issue 19, docs/session-format.md "Damaged
// recordings"): overlapping and unsorted pushes warn, a push partly outside
// the recording warns and loses the features it cannot have, one wholly
// outside and a cut-off row are exit 2.
#include <gtest/gtest.h>

#include "damaged_session.h"
#include "pushlab/io/csv_reader.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

using test::expect_has;

const char kHeader[] =
    "push_id,t_start,theta_deg,alpha_deg,distance_mm,sequence,repeat,label,"
    "spring_disp_mm\n";

fs::path with_pushes(const std::string& name, const std::string& rows) {
  const fs::path dir = test::session_copy(name);
  test::write_text(dir / "pushes.csv", kHeader + rows);
  return dir;
}

TEST(DamagedPushes, OverlappingWindowsWarnNamingBothPushes) {
  // Windows [t_start - 0.3, t_start + 3.5] s: 1.8 s in common.
  const fs::path dir = with_pushes(
      "pushes-overlap", "0,2,0,0,4,0,0,,2.265\n1,4,0,0,5,0,0,,2.487\n");
  const test::RunResult r = test::info(dir);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  expect_has(r, (dir / "pushes.csv").string() +
                    ":3: push 1's window [3.7, 7.5] s overlaps push 0's "
                    "[1.7, 5.5] s (line 2) by 1.8 s: each push's features "
                    "include the other's motion");
}

TEST(DamagedPushes, UnsortedRowsWarnAndKeepTheFileOrder) {
  const fs::path dir = with_pushes(
      "pushes-unsorted", "1,7,0,0,5,0,0,,2.487\n0,2,0,0,4,0,0,,2.265\n");
  const test::RunResult r = test::extract(dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_has(r, (dir / "pushes.csv").string() +
                    ":3: push 0 (t_start 2 s) comes after push 1 (t_start 7 "
                    "s, line 2): rows not in time order; they are used in the "
                    "file's order");
  const CsvTable t =
      read_csv((dir.parent_path() / "out" / "pushes.csv").string());
  ASSERT_EQ(t.rows.size(), 2u);
  const int id = t.require_column("push_id"),
            ok = t.require_column("haptic_ok");
  EXPECT_EQ(t.rows[0][id], "1");
  EXPECT_EQ(t.rows[1][id], "0");
  EXPECT_EQ(t.rows[0][ok], "1");
  EXPECT_EQ(t.rows[1][ok], "1");
}

TEST(DamagedPushes, PushRunningPastTheRecordingLosesItsFeaturesWithReasons) {
  // The recording ends at 13.933 s (the last frame): a push at 12 s has
  // [11.7, 13.93] s of its window [11.7, 15.5] s.
  const fs::path dir = with_pushes(
      "pushes-past-end", "0,2,0,0,4,0,0,,2.265\n1,12,0,0,5,0,0,,2.487\n");
  const test::RunResult i = test::info(dir);
  EXPECT_EQ(i.exit_code, 0) << i.output;
  expect_has(i, (dir / "pushes.csv").string() +
                    ":3: push 1 window only 58.7% inside the recording");
  const test::RunResult r = test::extract(dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const CsvTable t =
      read_csv((dir.parent_path() / "out" / "pushes.csv").string());
  const int reason = t.require_column("reason");
  EXPECT_EQ(t.rows[0][reason], "");
  EXPECT_EQ(t.rows[1][reason],
            "haptic: window past the BioTac log; visual: window past the "
            "recording");
}

TEST(DamagedPushes, PushWhollyAfterTheRecordingIsExitTwo) {
  const fs::path dir = with_pushes(
      "pushes-after-end", "0,2,0,0,4,0,0,,2.265\n1,30,0,0,5,0,0,,2.487\n");
  const test::RunResult r = test::info(dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  expect_has(r, (dir / "pushes.csv").string() +
                    ":3: push 1: window [29.7, 33.5] s lies outside the "
                    "recording");
}

TEST(DamagedPushes, RowCutOffIsExitTwoNamingTheLine) {
  const fs::path dir =
      with_pushes("pushes-cut", "0,2,0,0,4,0,0,,2.265\n1,7,0,");
  const test::RunResult r = test::info(dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  expect_has(r, (dir / "pushes.csv").string() +
                    ":3: expected 9 cells as in the header, got 4: a row cut "
                    "off, or a missing value?");
}

}  // namespace
}  // namespace pushlab
