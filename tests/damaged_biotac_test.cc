// Damaged BioTac logs (issue 19, docs/session-format.md "Damaged
// recordings"): a clock reset, a block written twice and a cut-off last
// line are exit 2 saying what happened; a change of sampling rate warns; a
// finger that goes constant (sensor died) leaves its pushes' haptic
// features missing with the reason, not zero.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <sstream>

#include "damaged_session.h"
#include "pushlab/io/csv_reader.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

using test::expect_has;

std::vector<std::string> lines_of(const fs::path& file) {
  std::istringstream in(test::read_text(file));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

void write_lines(const fs::path& file, const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  test::write_text(file, text);
}

// biotac.csv of dir replaced by lines, then extract.
test::RunResult extract_with_log(const fs::path& dir,
                                 const std::vector<std::string>& lines) {
  write_lines(dir / "biotac.csv", lines);
  return test::extract(dir);
}

// The time cell of a biotac.csv line, and the rest from the first comma.
double time_of(const std::string& line) {
  return std::stod(line.substr(0, line.find(',')));
}
std::string values_of(const std::string& line) {
  return line.substr(line.find(','));
}

// Line n (1-based) of the file is lines[n - 1]; the header is line 1.
TEST(DamagedBiotac, ClockResetIsExitTwoNamingTheLineAndTheJump) {
  const fs::path dir = test::session_copy("biotac-reset");
  std::vector<std::string> lines = lines_of(dir / "biotac.csv");
  // From line 701 on the clock restarts 7 s earlier.
  for (size_t i = 700; i < lines.size(); ++i) {
    lines[i] =
        fmt::format("{:.5f}", time_of(lines[i]) - 7) + values_of(lines[i]);
  }
  write_lines(dir / "biotac.csv", lines);
  const test::RunResult r = test::info(dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  const double before = time_of(lines[699]), after = time_of(lines[700]);
  expect_has(r, fmt::format("error: {}:701: time {} s goes back before the "
                            "previous sample's {} s (line 700): the clock "
                            "went back {} s (a clock reset?); expected "
                            "strictly increasing times",
                            (dir / "biotac.csv").string(), after, before,
                            before - after));
}

TEST(DamagedBiotac, BlockWrittenTwiceIsExitTwoNamingBothBlocks) {
  const fs::path dir = test::session_copy("biotac-duplicate");
  std::vector<std::string> lines = lines_of(dir / "biotac.csv");
  // Lines 400-449 again after line 449: lines 450-499 repeat them.
  lines.insert(lines.begin() + 449, lines.begin() + 399, lines.begin() + 449);
  write_lines(dir / "biotac.csv", lines);
  const test::RunResult r = test::info(dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  expect_has(r, fmt::format("error: {}:450: time {} s goes back before the "
                            "previous sample's {} s (line 449): lines 450-499 "
                            "repeat the times of lines 400-449 (a block "
                            "written twice?); expected strictly increasing "
                            "times",
                            (dir / "biotac.csv").string(), time_of(lines[399]),
                            time_of(lines[448])));
}

TEST(DamagedBiotac, LastLineCutOffIsExitTwoNamingIt) {
  const fs::path dir = test::session_copy("biotac-cut");
  std::string text = test::read_text(dir / "biotac.csv");
  const size_t last = text.rfind('\n', text.size() - 2) + 1;
  text = text.substr(0, last + 9);  // "13.9945,1" of the last row
  test::write_text(dir / "biotac.csv", text);
  const long line = static_cast<long>(lines_of(dir / "biotac.csv").size());
  const test::RunResult r = test::info(dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  expect_has(r, fmt::format("error: {}:{}: expected 6 cells as in the "
                            "header, got 2: a row cut off, or a missing value?",
                            (dir / "biotac.csv").string(), line));
}

TEST(DamagedBiotac, SampleRateThatHalvesWarnsWhere) {
  const fs::path dir = test::session_copy("biotac-rate");
  const std::vector<std::string> lines = lines_of(dir / "biotac.csv");
  // Every second sample dropped from 7 s on: 100 Hz, then 50 Hz.
  std::vector<std::string> kept(lines.begin(), lines.begin() + 2);
  for (size_t i = 2; i < lines.size(); ++i) {
    if (time_of(lines[i]) < 7 || i % 2 == 0) kept.push_back(lines[i]);
  }
  write_lines(dir / "biotac.csv", kept);
  const test::RunResult r = test::info(dir);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  expect_has(r, (dir / "biotac.csv").string() +
                    ": the sample interval changes from 0.01");
  expect_has(r, " s to 0.02");
  expect_has(r, "instants are interpolated at either rate");
  // Both pushes' windows are still covered: no samples are lost.
  expect_has(r, "2 of 2 fully covered");
}

// The push finger (ff) reads one value from 6 s on: push 1 (t_start 7 s)
// has no haptic features and says why; push 0 keeps the undamaged ones.
TEST(DamagedBiotac, FingerThatGoesConstantLosesItsPushesHapticFeatures) {
  const fs::path dir = test::session_copy("biotac-dead-finger");
  std::vector<std::string> lines = lines_of(dir / "biotac.csv");
  ASSERT_EQ(lines[0], "t,th_pdc,ff_pdc,mf_pdc,rf_pdc,lf_pdc");
  for (size_t i = 1; i < lines.size(); ++i) {
    if (time_of(lines[i]) < 6) continue;
    std::vector<std::string> cells;
    std::stringstream row(lines[i]);
    for (std::string c; std::getline(row, c, ',');) cells.push_back(c);
    cells[2] = "1874";
    lines[i] = fmt::format("{}", fmt::join(cells, ","));
  }
  const test::RunResult r = extract_with_log(dir, lines);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_has(r,
             "1 of 2 pushes lack features (1 x haptic: push finger's PDC "
             "constant through the window (sensor dead?))");
  const fs::path undamaged = dir.parent_path() / "undamaged";
  ASSERT_EQ(test::run(test::pushlab() + " extract -q -j 2 " +
                      test::q(test::short_session("mp4")) + " -o " +
                      test::q(undamaged))
                .exit_code,
            0);
  const CsvTable got =
      read_csv((dir.parent_path() / "out" / "pushes.csv").string());
  const CsvTable want = read_csv((undamaged / "pushes.csv").string());
  ASSERT_EQ(got.rows.size(), 2u);
  const int pk1 = got.require_column("pk1"),
            ok = got.require_column("haptic_ok");
  const int reason = got.require_column("reason");
  EXPECT_EQ(got.rows[0][pk1], want.rows[0][pk1]);
  EXPECT_EQ(got.rows[0][ok], "1");
  EXPECT_EQ(got.rows[1][pk1], "");
  EXPECT_EQ(got.rows[1][ok], "0");
  EXPECT_EQ(got.rows[1][reason],
            "haptic: push finger's PDC constant through the window (sensor "
            "dead?)");
}

TEST(DamagedBiotac, RowsMissingForASecondAreAGap) {
  const fs::path dir = test::session_copy("biotac-gap");
  const std::vector<std::string> lines = lines_of(dir / "biotac.csv");
  std::vector<std::string> kept;
  for (size_t i = 0; i < lines.size(); ++i) {
    const double t = i == 0 ? 0 : time_of(lines[i]);
    if (i == 0 || t < 8 || t >= 9) kept.push_back(lines[i]);
  }
  const test::RunResult r = extract_with_log(dir, kept);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // 8..9 s lies in push 1's window (7 s + [-0.3, 3.5] s) and holds its
  // instant 7 + 1.75 s.
  expect_has(r,
             "1 of 2 pushes lack features (1 x haptic: BioTac samples "
             "missing in the window (a gap))");
  const test::RunResult i = test::info(dir);
  expect_has(i, "1 gaps, largest 1.0");
}

}  // namespace
}  // namespace pushlab
