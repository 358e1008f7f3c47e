// Usage messages that say what was given and what was expected (issue 19),
// and extract's reason why a push's features are missing.
#include <gtest/gtest.h>

#include "pushlab/io/csv_reader.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

// A push table of six pushes with every feature but `drop` (a column).
fs::path table_without(const fs::path& dir, const std::string& drop) {
  const std::vector<std::string> columns{
      "session",   "push_id",  "theta_deg", "alpha_deg", "distance_mm", "pk1",
      "pk2",       "pk3",      "pk4",       "vr_x",      "vr_y",        "vr_z",
      "delta_deg", "trans_mm", "haptic_ok", "visual_ok"};
  std::string text;
  for (const std::string& c : columns) {
    if (c == drop) continue;
    text += (text.empty() ? "" : ",") + c;
  }
  text += "\n";
  for (int i = 0; i < 6; ++i) {
    const std::vector<std::string> cells{"s",
                                         std::to_string(i),
                                         std::to_string(-60 + 30 * (i % 3)),
                                         std::to_string(-45 + 15 * (i / 3)),
                                         "8",
                                         std::to_string(10 + i),
                                         std::to_string(-5 - i * i),
                                         "0.5",
                                         std::to_string(4 + i % 2),
                                         "0",
                                         "0",
                                         "-0.02",
                                         std::to_string(1 + 0.3 * i),
                                         "1",
                                         "1",
                                         "1"};
    std::string row;
    for (size_t k = 0; k < columns.size(); ++k) {
      if (columns[k] == drop) continue;
      row += (row.empty() ? "" : ",") + cells[k];
    }
    text += row + "\n";
  }
  const fs::path file = dir / ("no_" + drop + ".csv");
  test::write_text(file, text);
  return file;
}

TEST(UsageMessages, NegativeJobsSaysAWholeNumberIsExpected) {
  const test::RunResult r =
      test::run(test::pushlab() + " extract nowhere -o out -j -1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--jobs: expected a whole number >= 0 (0: all "
                          "cores), got '-1'"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("1797693"), std::string::npos) << r.output;
}

TEST(UsageMessages, DirectoryForATableAndFileForASessionSayWhatWasExpected) {
  const fs::path dir = test::fresh_dir("usage-kinds");
  test::write_text(dir / "s1/session.yaml", "pushlab_session: 1\n");
  test::RunResult r =
      test::run(test::pushlab() + " fit " + test::q(dir / "s1") + " -o " +
                test::q(dir / "fit"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find((dir / "s1").string() +
                          ": a directory, not a file: expected a CSV table"),
            std::string::npos)
      << r.output;
  r = test::run(test::pushlab() + " info " + test::q(dir / "s1/session.yaml"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("session.yaml: a file, not a directory: expected a "
                          "session directory, the one holding session.yaml (" +
                          (dir / "s1").string() + ")"),
            std::string::npos)
      << r.output;
}

TEST(UsageMessages, AMissingColumnIsNamedNotTakenForEmptyCells) {
  const fs::path dir = test::fresh_dir("usage-columns");
  test::RunResult r = test::run(
      test::pushlab() + " reward-map " + test::q(table_without(dir, "pk2")) +
      " --manipulation yaw -o " + test::q(dir / "map"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("no_pk2.csv: R_H needs pk1, pk2, pk4: the table has "
                          "no column pk2"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "map"));
  r = test::run(test::pushlab() + " fit " + test::q(table_without(dir, "pk4")) +
                " --law haptic_map -o " + test::q(dir / "fit"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("law haptic_map: delta_deg against [pk1, pk2, pk4, "
                          "1]: the table has no column pk4"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "fit"));
  r = test::run(test::pushlab() + " fit " +
                test::q(table_without(dir, "delta_deg")) +
                " --law direction -o " + test::q(dir / "fit"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("law direction: delta_deg against alpha_deg: the "
                          "table has no column delta_deg"),
            std::string::npos)
      << r.output;
  r = test::run(test::pushlab() + " simulate train " +
                test::q(table_without(dir, "pk2")) + " --manipulation yaw -o " +
                test::q(dir / "sim"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("no_pk2.csv: the pk2 network needs pk2: the table "
                          "has no column pk2"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "sim"));
  // With every column the same table fits: 6 pushes for 4 parameters.
  r = test::run(test::pushlab() + " fit " + test::q(table_without(dir, "x")) +
                " --law haptic_map -q -o " + test::q(dir / "fit"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

// A push whose window runs past the end of the recording: empty features,
// the reason in pushes.csv and counted on stderr.
TEST(ExtractReasons, WindowPastTheRecordingIsSaidPerPushAndCounted) {
  const fs::path dir = test::fresh_dir("extract-reasons");
  fs::copy(test::generated_session("harden-mdir",
                                   "multi-direction --pushes 2 --resolution "
                                   "320x240 --duration-scale 0.5"),
           dir / "s1", fs::copy_options::recursive);
  // Push 1 starts 2 s before the recording ends (the window is 7 s long).
  const CsvTable log = read_csv((dir / "s1/pushes.csv").string());
  const CsvTable biotac = read_csv((dir / "s1/biotac.csv").string());
  const double t_end = biotac.number(biotac.rows.size() - 1, 0);
  std::string text = test::read_text(dir / "s1/pushes.csv");
  const std::string start = log.rows[1][log.require_column("t_start")];
  const size_t at = text.find("\n1," + start + ",");
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at + 3, start.size(), std::to_string(t_end - 2));
  test::write_text(dir / "s1/pushes.csv", text);

  const test::RunResult r =
      test::run(test::pushlab() + " extract " + test::q(dir / "s1") +
                " -j 1 -o " + test::q(dir / "out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("warning: 1 of 2 pushes lack features (1 x haptic: "
                          "window past the BioTac log, 1 x visual: window past "
                          "the recording)"),
            std::string::npos)
      << r.output;
  const CsvTable pushes = read_csv((dir / "out/pushes.csv").string());
  const int reason = pushes.require_column("reason");
  EXPECT_EQ(pushes.rows[0][reason], "");
  EXPECT_EQ(pushes.rows[1][reason],
            "haptic: window past the BioTac log; visual: window past the "
            "recording");
  EXPECT_EQ(pushes.rows[1][pushes.require_column("pk1")], "");
  EXPECT_EQ(pushes.rows[1][pushes.require_column("vr_x")], "");
  // Before the carried push-log columns.
  EXPECT_EQ(pushes.header.at(reason + 1), "repeat");
}

}  // namespace
}  // namespace pushlab
