// biotac.columns and biotac.time_unit (docs/session-format.md), the trailing
// comma, and the messages that list every problem of a BioTac log at once.
// The real biotac-slide logs are read through a mapping and compared with
// the file as parsed here, with no pushlab code.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "io_test_session.h"
#include "pushlab/io/biotac_log.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/session.h"
#include "pushlab/io/session_manifest.h"

namespace pushlab {
namespace {

using testing::test_dir;
using testing::write_text;

const std::vector<std::string> kShadowOrder{"ff", "mf", "rf", "lf", "th"};

// The six biotac-slide logs and their data rows (wc -l less the header).
const std::vector<std::pair<std::string, size_t>> kSlideLogs{
    {"mat1_1_bio.csv", 600},  {"mat1_2_bio.csv", 600},
    {"mat10_1_bio.csv", 800}, {"mat10_2_bio.csv", 800},
    {"mat20_1_bio.csv", 800}, {"mat20_2_bio.csv", 799}};

std::filesystem::path slide_dir() { return test::real_data("biotac-slide"); }

// A slide log by column name, parsed with getline and strtod; the empty cell
// after each row's trailing comma is skipped.
std::map<std::string, std::vector<double>> parse_slide_log(
    const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ',');) {
    names.push_back(name);
  }
  std::map<std::string, std::vector<double>> columns;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string cell;
    for (size_t c = 0; c < names.size() && std::getline(row, cell, ','); ++c) {
      columns[names[c]].push_back(std::strtod(cell.c_str(), nullptr));
    }
  }
  return columns;
}

// The tests on the real logs fail when the logs are not there.
class IoBiotacSlide : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(std::filesystem::is_directory(slide_dir()))
        << slide_dir() << ": the real recordings are part of the checkout";
  }
};

// Options whose messages name the manifest /lab/session.yaml.
BiotacReadOptions lab_options() {
  BiotacReadOptions o;
  o.manifest = "/lab/session.yaml";
  return o;
}

BiotacReadOptions full_slide_mapping() {
  BiotacReadOptions o = lab_options();
  o.columns = {{"t", "timestamp"}, {"ff_pdc", "pdc"},  {"ff_tdc", "tdc"},
               {"ff_tac", "tac"},  {"ff_pac", "pac*"}, {"ff_e", "ele*"}};
  return o;
}

std::string read_error(const std::string& path, const BiotacReadOptions& o,
                       const std::string& push_finger = "ff") {
  try {
    read_biotac_log(path, kShadowOrder, push_finger, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

std::string text_error(const std::string& name, const std::string& text,
                       const BiotacReadOptions& o = {}) {
  const auto dir = test_dir(name);
  write_text(dir / "biotac.csv", text);
  return read_error((dir / "biotac.csv").string(), o);
}

BiotacLog read_text(const std::string& name, const std::string& text,
                    const BiotacReadOptions& o = {}) {
  const auto dir = test_dir(name);
  write_text(dir / "biotac.csv", text);
  return read_biotac_log((dir / "biotac.csv").string(), kShadowOrder, "ff", o);
}

#define EXPECT_HAS(text, part) \
  EXPECT_NE((text).find(part), std::string::npos) << (text)

TEST_F(IoBiotacSlide, RealSlideLogsReadThroughTheMappingEqualTheFile) {
  for (const auto& [name, rows] : kSlideLogs) {
    SCOPED_TRACE(name);
    const auto path = slide_dir() / name;
    const auto file = parse_slide_log(path);
    ASSERT_EQ(file.at("pdc").size(), rows);
    const BiotacLog log = read_biotac_log(path.string(), kShadowOrder, "ff",
                                          full_slide_mapping());
    EXPECT_TRUE(log.mapped);
    EXPECT_FALSE(log.ros_form);
    ASSERT_EQ(log.t.size(), rows);
    EXPECT_EQ(log.t, file.at("timestamp"));
    ASSERT_EQ(log.pdc.size(), 1u);
    EXPECT_EQ(log.pdc.at("ff"), file.at("pdc"));
    EXPECT_EQ(log.extra.at("ff_tdc"), file.at("tdc"));
    EXPECT_EQ(log.extra.at("ff_tac"), file.at("tac"));
    // pac1..pac22 are the message's pac[0..21]; electrodes count from 1.
    for (int i = 1; i <= 22; ++i) {
      EXPECT_EQ(log.extra.at(fmt::format("ff_pac{}", i - 1)),
                file.at(fmt::format("pac{}", i)))
          << i;
    }
    for (int i = 1; i <= 19; ++i) {
      EXPECT_EQ(log.extra.at(fmt::format("ff_e{}", i)),
                file.at(fmt::format("ele{}", i)))
          << i;
    }
    EXPECT_EQ(log.extra.size(), 2u + 22u + 19u);
  }
}

TEST_F(IoBiotacSlide, FourLinesReadASlideLogAndTheRestKeepTheirNames) {
  BiotacReadOptions o;
  o.columns = {{"t", "timestamp"},
               {"ff_pdc", "pdc"},
               {"ff_pac", "pac*"},
               {"ff_e", "ele*"}};
  const auto path = slide_dir() / "mat20_2_bio.csv";
  const auto file = parse_slide_log(path);
  const BiotacLog log = read_biotac_log(path.string(), kShadowOrder, "ff", o);
  EXPECT_EQ(log.pdc.at("ff"), file.at("pdc"));
  EXPECT_EQ(log.extra.at("tdc"), file.at("tdc"));
  EXPECT_EQ(log.extra.at("tac"), file.at("tac"));
  EXPECT_EQ(log.extra.at("ff_pac21"), file.at("pac22"));
  EXPECT_EQ(log.extra.count("ff_pac22"), 0u);
  EXPECT_EQ(log.extra.count("pac1"), 0u);
  EXPECT_EQ(log.extra.size(), 43u);
}

TEST_F(IoBiotacSlide, UnmappedSlideLogGetsEveryProblemAndTheFixAtOnce) {
  const auto path = (slide_dir() / "mat1_1_bio.csv").string();
  const std::string msg = read_error(path, lab_options());
  EXPECT_HAS(msg, path + ": 2 problems:");
  EXPECT_HAS(msg, path +
                      ":1: missing required column 't'; column 'timestamp' "
                      "looks like the time: add `biotac: {columns: {t: "
                      "timestamp}}` to /lab/session.yaml");
  EXPECT_HAS(msg, path +
                      ":1: missing column 'ff_pdc' for push_finger ff (PDC "
                      "columns present: none); column 'pdc' looks like a "
                      "PDC: add `biotac: {columns: {ff_pdc: pdc}}`");
  EXPECT_HAS(msg,
             "`biotac: {columns: {t: timestamp, ff_pdc: pdc, ff_tdc: tdc, "
             "ff_tac: tac, ff_pac: pac*, ff_e: ele*}}`");
  // The trailing comma is read, not reported.
  EXPECT_EQ(msg.find("cells as in the header"), std::string::npos) << msg;

  // The proposed mapping, pasted into a session.yaml, reads the file.
  const std::string proposed = msg.substr(msg.rfind("`biotac: ") + 1);
  const auto dir = test_dir("columns-proposed");
  write_text(dir / "session.yaml",
             "pushlab_session: 1\nexperiment: other\nmanipulation: yaw\n"
             "push_finger: ff\nvideo: {file: v.mp4}\ntag: {id: 0, size_m: "
             "0.1}\n" +
                 proposed.substr(0, proposed.find('`')) + "\n");
  const SessionManifest m = read_session_manifest(dir.string());
  BiotacReadOptions from_yaml;
  from_yaml.columns = m.biotac.columns;
  EXPECT_EQ(from_yaml.columns, full_slide_mapping().columns);
  const BiotacLog log = read_biotac_log(path, kShadowOrder, "ff", from_yaml);
  EXPECT_EQ(log.pdc.at("ff"), parse_slide_log(path).at("pdc"));
}

TEST_F(IoBiotacSlide, MappingErrorsNameSessionYamlAndTheKeyAllAtOnce) {
  const auto path = (slide_dir() / "mat1_1_bio.csv").string();
  BiotacReadOptions o = lab_options();
  o.columns = {{"t", "Timestamp"},
               {"ff_pdc", "pdc"},
               {"ff_pac", "pac*"},
               {"ff_tac", "pac3"},
               {"ff_e", "electrode*"}};
  const std::string msg = read_error(path, o);
  EXPECT_HAS(msg, path + ": 3 problems:");
  EXPECT_HAS(msg,
             "/lab/session.yaml: key 'biotac.columns.t': column 'Timestamp' "
             "is not in " +
                 path + " (its columns: timestamp, tdc, tac, pdc, pac1,");
  EXPECT_HAS(msg, "did you mean 'timestamp'? names are exact");
  EXPECT_HAS(msg,
             "/lab/session.yaml: key 'biotac.columns.ff_tac': column 'pac3' "
             "is mapped by key 'biotac.columns.ff_pac' too; expected one "
             "native name per column");
  EXPECT_HAS(msg,
             "/lab/session.yaml: key 'biotac.columns.ff_e': pattern "
             "'electrode*' matches no column of");
  // t stays unmapped because its key failed: that is the first problem's.
  EXPECT_EQ(msg.find("maps no column to t"), std::string::npos) << msg;

  BiotacReadOptions no_pdc = lab_options();
  no_pdc.columns = {{"t", "timestamp"}, {"th_pdc", "pdc"}};
  const std::string msg2 = read_error(path, no_pdc);
  EXPECT_HAS(msg2,
             "/lab/session.yaml: key 'biotac.columns': maps no column to "
             "ff_pdc, the PDC of push_finger ff, and " +
                 path + " has no column 'ff_pdc' (PDC columns present: th)");
}

TEST(IoBiotacColumns, NumberedFamiliesMustRunWithoutGapsOrTwins) {
  BiotacReadOptions o;
  o.columns = {{"t", "time"}, {"ff_pdc", "p"}, {"ff_e", "el_*"}};
  const std::string gap = text_error(
      "columns-gap", "time,p,el_0,el_1,el_3\n0,1,2,3,4\n1,1,2,3,4\n", o);
  EXPECT_HAS(gap,
             "key 'biotac.columns.ff_e': pattern 'el_*' matches numbers 0 to "
             "3 with 2 missing");
  const std::string twin =
      text_error("columns-twin", "time,p,el_1,el_01\n0,1,2,3\n1,1,2,3\n", o);
  EXPECT_HAS(twin,
             "pattern 'el_*' matches both 'el_1' and 'el_01' as number 1");
  // A family numbered from 0 in the file is still ff_e1.. natively.
  const BiotacLog log =
      read_text("columns-from-0", "time,p,el_0,el_1\n0,1,2,3\n1,1,5,6\n", o);
  EXPECT_EQ(log.extra.at("ff_e1"), (std::vector<double>{2, 5}));
  EXPECT_EQ(log.extra.at("ff_e2"), (std::vector<double>{3, 6}));
  EXPECT_EQ(log.extra.size(), 2u);
}

TEST(IoBiotacColumns, ANativeColumnAndAMappedOneCannotShareAName) {
  BiotacReadOptions o;
  o.columns = {{"ff_pdc", "pdc"}};
  const std::string msg =
      text_error("columns-conflict", "t,ff_pdc,pdc\n0,1,2\n1,1,2\n", o);
  EXPECT_HAS(msg, "session.yaml: key 'biotac.columns.ff_pdc': ");
  EXPECT_HAS(msg,
             "biotac.csv has a column 'ff_pdc' of its own, and this key gives "
             "that name to another column");
  // A file with native names needs keys only for the names that differ.
  BiotacReadOptions t_only;
  t_only.columns = {{"t", "stamp"}};
  const BiotacLog log = read_text(
      "columns-overlay", "stamp,ff_pdc,th_pdc\n0,1,2\n1,3,4\n", t_only);
  EXPECT_EQ(log.t, (std::vector<double>{0, 1}));
  EXPECT_EQ(log.pdc.at("ff"), (std::vector<double>{1, 3}));
  EXPECT_EQ(log.pdc.at("th"), (std::vector<double>{2, 4}));
  EXPECT_TRUE(log.extra.empty());
}

TEST(IoBiotacColumns, ATrailingCommaOnEveryRowIsDroppedAndNothingElse) {
  const BiotacLog log = read_text("trailing-rows", "t,ff_pdc\n0,1,\n0.01,2,\n");
  EXPECT_EQ(log.t, (std::vector<double>{0, 0.01}));
  EXPECT_EQ(log.pdc.at("ff"), (std::vector<double>{1, 2}));
  EXPECT_TRUE(log.extra.empty());
  const BiotacLog both =
      read_text("trailing-both", "t,ff_pdc,\r\n0,1,\r\n0.01,2,\r\n");
  EXPECT_EQ(both.pdc.at("ff"), (std::vector<double>{1, 2}));
  const BiotacLog header_only =
      read_text("trailing-header", "t,ff_pdc,\n0,1\n0.01,2\n");
  EXPECT_EQ(header_only.pdc.at("ff"), (std::vector<double>{1, 2}));

  struct Case {
    std::string text;
    std::string expect;
  } cases[] = {
      {"t,ff_pdc\n0,1,\n0.01,2,7\n",
       "biotac.csv:3: cell 3 '7' lies past the last named column 'ff_pdc'; "
       "expected it empty, as the trailing comma of line 2"},
      {"t,ff_pdc\n0,1,\n0.01,2\n",
       "biotac.csv:3: expected 2 cells as in the header and a trailing comma "
       "as on line 2, got 2 without it"},
      {"t,ff_pdc\n0,1\n0.01,2,\n",
       "biotac.csv:3: expected 2 cells as in the header, got 3: this row ends "
       "in a comma and line 2 does not"},
      {"t,ff_pdc,ff_e1\n0,,3,\n0.01,2,3,\n",
       "biotac.csv:2: column 'ff_pdc': expected a finite number, got '' (an "
       "empty cell: leave a missing sample out)"},
      {"t,,ff_pdc\n0,1,2\n0.01,1,2\n",
       "biotac.csv:1: header column 2 has no name"},
      {"t,ff_pdc\n0,1\n0.01\n",
       "biotac.csv:3: expected 2 cells as in the header, got 1: a row cut off"},
      {"t,ff_pdc\n0,1\n0,01,2\n",
       "biotac.csv:3: expected 2 cells as in the header, got 3: a stray "
       "separator, or a decimal comma"},
  };
  int i = 0;
  for (const auto& c : cases) {
    const std::string msg =
        text_error("trailing-bad-" + std::to_string(i++), c.text);
    EXPECT_HAS(msg, c.expect);
  }
}

TEST(IoBiotacColumns, EveryProblemOfAFileComesInOneMessage) {
  const std::string msg = text_error(
      "all-at-once",
      "t,ff_pdc,ff_e1\n0,1,2\n0.01,x,2\n0.02,3,2\n0.02,4,2\n0.04,5\n");
  EXPECT_HAS(msg, "biotac.csv: 3 problems:\n  ");
  EXPECT_HAS(msg,
             "biotac.csv:3: column 'ff_pdc': expected a finite number, "
             "got 'x'");
  EXPECT_HAS(msg,
             "biotac.csv:5: time 0.02 s repeats the previous sample's "
             "0.02 s (line 4)");
  EXPECT_HAS(msg, "biotac.csv:6: expected 3 cells as in the header, got 2");

  // One bad column on many lines: five listed, the rest counted.
  std::string text = "t,ff_pdc\n";
  for (int i = 0; i < 12; ++i) text += fmt::format("{},nan\n", i);
  const std::string many = text_error("many-alike", text);
  EXPECT_HAS(many, "biotac.csv: 12 problems:");
  EXPECT_HAS(many,
             "biotac.csv:6: column 'ff_pdc': expected a finite number, "
             "got 'nan'");
  EXPECT_EQ(many.find("biotac.csv:7:"), std::string::npos) << many;
  EXPECT_HAS(many,
             "biotac.csv: 7 more lines with column 'ff_pdc': expected a "
             "finite number, the last line 13");
}

TEST(IoBiotacColumns, TimeUnitsConvertCountsExactly) {
  BiotacReadOptions ms;
  ms.columns = {{"t", "stamp_ms"}};
  ms.time_unit = "ms";
  const BiotacLog a = read_text(
      "unit-ms", "stamp_ms,ff_pdc\n1581072654214,1\n1581072654224,2\n", ms);
  EXPECT_NEAR(a.t[0], std::strtod("1581072654.214", nullptr), 2.4e-7);
  EXPECT_NEAR(a.t[1] - a.t[0], 0.010, 4.8e-7);
  BiotacReadOptions ns;
  ns.time_unit = "ns";
  const BiotacLog b =
      read_text("unit-ns",
                "t,ff_pdc\n1581072654214555703,1\n1581072654224550523,2\n", ns);
  EXPECT_NEAR(b.t[0], std::strtod("1581072654.214555703", nullptr), 2.4e-7);
  EXPECT_NEAR(b.t[1], std::strtod("1581072654.224550523", nullptr), 2.4e-7);
  // A decimal count converts as a number: 12.5 ms.
  ms.columns.clear();
  const BiotacLog c = read_text("unit-ms-dec", "t,ff_pdc\n0,1\n12.5,2\n", ms);
  EXPECT_DOUBLE_EQ(c.t[1], 0.0125);
  EXPECT_HAS(text_error("unit-ms-bad", "t,ff_pdc\n0,1\n1e,2\n", ms),
             "biotac.csv:3: column 't': expected a finite number of ms, got "
             "'1e'");
  // The name says ms and nothing maps it: the hint says so too.
  EXPECT_HAS(text_error("unit-hint", "stamp_ms,ff_pdc\n0,1\n10,2\n"),
             "column 'stamp_ms' looks like the time: add `biotac: {time_unit: "
             "ms, columns: {t: stamp_ms}}`");
  // rostopic -p logs have their own time and finger keys.
  EXPECT_HAS(
      text_error("unit-ros", "%time,field.tactiles0.pdc\n1,2\n2,3\n", ms),
      "session.yaml: key 'biotac.time_unit': applies to a CSV log, but");
}

const char* kManifest =
    "pushlab_session: 1\nexperiment: other\nmanipulation: yaw\n"
    "push_finger: ff\nvideo: {file: v.mp4}\ntag: {id: 0, size_m: 0.1}\n";

TEST(IoBiotacColumns, ManifestKeepsTheKeysInOrderAndTheWriterRoundTrips) {
  const auto dir = test_dir("columns-manifest");
  write_text(dir / "session.yaml",
             std::string(kManifest) +
                 "biotac:\n  time_unit: ns\n  columns:\n    t: stamp\n"
                 "    th_pdc: \"PDC (th)\"\n    th_e: \"*_el\"\n"
                 "    th_pac: pac\n");
  const SessionManifest m = read_session_manifest(dir.string());
  const std::vector<std::pair<std::string, std::string>> expected{
      {"t", "stamp"},
      {"th_pdc", "PDC (th)"},
      {"th_e", "*_el"},
      {"th_pac", "pac"}};
  EXPECT_EQ(m.biotac.columns, expected);
  EXPECT_EQ(m.biotac.time_unit, std::optional<std::string>("ns"));
  write_session_manifest((dir / "session.yaml").string(), m);
  const std::string first = testing::read_text(dir / "session.yaml");
  const SessionManifest r = read_session_manifest(dir.string());
  EXPECT_EQ(r.biotac.columns, expected);
  EXPECT_EQ(r.biotac.time_unit, m.biotac.time_unit);
  write_session_manifest((dir / "session.yaml").string(), r);
  EXPECT_EQ(testing::read_text(dir / "session.yaml"), first);
  // Unset, both keys are left out.
  SessionManifest none = r;
  none.biotac.columns.clear();
  none.biotac.time_unit.reset();
  write_session_manifest((dir / "session.yaml").string(), none);
  const std::string text = testing::read_text(dir / "session.yaml");
  EXPECT_EQ(text.find("\n  columns:"), std::string::npos) << text;
  EXPECT_EQ(text.find("\n  time_unit:"), std::string::npos) << text;
  EXPECT_HAS(first, "\n  time_unit: ns\n  columns:\n    t: stamp\n");
}

TEST(IoBiotacColumns, ManifestRejectsBadColumnKeysNamingThem) {
  struct Case {
    std::string biotac;
    std::string expect;
  } cases[] = {
      {"{columns: {t: timestamp, ff_pcd: pdc}}",
       "key 'biotac.columns.ff_pcd': unknown native name (allowed here: t, "
       "<finger>_pdc, <finger>_tdc, <finger>_tac, <finger>_pac, <finger>_e "
       "with finger one of th ff mf rf lf)"},
      {"{columns: {xx_pdc: pdc}}", "key 'biotac.columns.xx_pdc': unknown"},
      {"{columns: {ff_pdc: pdc*}}",
       "key 'biotac.columns.ff_pdc': expected a column name, got the pattern "
       "'pdc*'"},
      {"{columns: {ff_e: ele}}",
       "key 'biotac.columns.ff_e': expected a pattern for the numbered "
       "electrode columns, such as ele*, got 'ele'"},
      {"{columns: {ff_pac: pac**}}",
       "key 'biotac.columns.ff_pac': expected a pattern with one `*`"},
      {"{columns: {ff_pac: '*'}}",
       "key 'biotac.columns.ff_pac': expected a pattern with one `*`"},
      {"{columns: {ff_pdc: pdc, th_pdc: pdc}}",
       "key 'biotac.columns.th_pdc': column 'pdc' is mapped by key "
       "'biotac.columns.ff_pdc' too; expected one native name per column"},
      {"{columns: {t: a, t: b}}", "key 'biotac.columns.t': duplicate key"},
      {"{columns: {}}",
       "key 'biotac.columns': expected a mapping of native names to the "
       "file's columns, such as {t: timestamp, ff_pdc: pdc}, got an empty "
       "one"},
      {"{columns: [t, timestamp]}",
       "key 'biotac.columns': expected a mapping of native names"},
      {"{columns: {t: }}",
       "key 'biotac.columns.t': expected a non-empty "
       "string, got nothing"},
      {"{time_unit: min}",
       "key 'biotac.time_unit': expected one of s | ms | us | ns, got 'min'"},
      {"{colums: {t: x}}",
       "key 'biotac.colums': unknown key (allowed here: "
       "file, topic, clock_offset_s, fingers, "
       "time_unit, columns)"},
  };
  int i = 0;
  for (const auto& c : cases) {
    const auto dir = test_dir("columns-manifest-bad-" + std::to_string(i++));
    write_text(dir / "session.yaml",
               std::string(kManifest) + "biotac: " + c.biotac + "\n");
    std::string msg = "accepted";
    try {
      read_session_manifest(dir.string());
    } catch (const InputError& e) {
      msg = e.what();
    }
    EXPECT_HAS(msg, (dir / "session.yaml").string() + ": " + c.expect);
  }
}

// A whole session: the io tests' video with the real log beside it.
TEST_F(IoBiotacSlide, SessionReadsTheRealLogThroughSessionYaml) {
  const auto dir = testing::make_session("columns-session");
  const auto real = slide_dir() / "mat10_1_bio.csv";
  std::filesystem::copy_file(real, dir / "mat10_1_bio.csv");
  SessionManifest m = testing::test_manifest({});
  m.biotac.file = "mat10_1_bio.csv";
  m.biotac.columns = full_slide_mapping().columns;
  const auto file = parse_slide_log(real);
  m.biotac.clock_offset_s = -file.at("timestamp").front();
  write_session_manifest((dir / "session.yaml").string(), m);

  const Session s = open_session(dir.string());
  EXPECT_EQ(s.manifest.biotac.columns, m.biotac.columns);
  EXPECT_EQ(s.biotac.pdc.at("ff"), file.at("pdc"));
  EXPECT_EQ(s.biotac.t, file.at("timestamp"));
  const auto r = testing::run_pushlab("info '" + dir.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_HAS(r.out, "mat10_1_bio.csv (biotac.columns form): 800 samples");
  EXPECT_HAS(r.out, "PDC of ff; 43 other channels");

  // The same key wrong: exit 2 naming session.yaml and the key.
  m.biotac.columns[1].second = "PDC";
  write_session_manifest((dir / "session.yaml").string(), m);
  const auto bad = testing::run_pushlab("info '" + dir.string() + "'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_HAS(bad.err, (dir / "session.yaml").string() +
                          ": key 'biotac.columns.ff_pdc': column 'PDC' is not "
                          "in");
}

}  // namespace
}  // namespace pushlab
