// pushlab extract and pushlab check (docs/cli.md): outputs, provenance, exit
// codes, and check's verdict on faithful and corrupted extractions.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <regex>

#include "pushlab/features/push_features.h"
#include "pushlab/features/rotation.h"
#include "pushlab/io/csv_reader.h"
#include "pushlab/io/csv_writer.h"
#include "pushlab/io/push_table.h"
#include "pushlab/io/session.h"
#include "pushlab/io/sha256.h"
#include "test_support.h"
#include "truth_track.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

const char* kSmall =
    "hybrid-direction --noise 0 --occlusion 0 --duration-scale 0.25 "
    "--pushes 4 --fps 10 --seed 41 --resolution 320x240";

fs::path small_session() {
  return test::generated_session("extract-small", kSmall);
}

using test::q;

// A table back to CSV text (cells hold no separators here).
std::string csv_text(const CsvTable& t) {
  std::string text;
  for (size_t i = 0; i < t.header.size(); ++i) {
    if (i) text += ',';
    text += t.header[i];
  }
  text += "\n";
  for (const auto& row : t.rows) {
    for (size_t i = 0; i < row.size(); ++i) {
      if (i) text += ',';
      text += row[i];
    }
    text += "\n";
  }
  return text;
}

// An extract output made from the truth track: what a perfect tracker gives.
fs::path faithful_output(const std::string& name) {
  const fs::path session = small_session();
  const fs::path out = test::fresh_dir(name);
  SessionOpenOptions open;
  open.scan_video = false;
  const Session s = open_session(session.string(), open);
  const Track track = test::track_from_truth(session);
  test::write_text(out / "pushes.csv",
                   push_table_csv(compute_session_features(s, track)));
  test::write_text(out / "track.csv", track_table_csv(track));
  nlohmann::json prov;
  prov["options"]["session"] = session.string();
  test::write_text(out / "provenance.json", prov.dump(2));
  return out;
}

TEST(Extract, WritesEveryOutputWithProvenance) {
  const fs::path session = small_session();
  const fs::path out = test::fresh_dir("extract-run") / "out";
  const test::RunResult r =
      test::run(test::pushlab() + " extract " + q(session) + " -o " + q(out) +
                " --plots -j 2 -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"track.csv", "pushes.csv", "signals.png",
                        "provenance.json", "pushes/0.png", "pushes/3.png"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  const CsvTable pushes = read_csv((out / "pushes.csv").string());
  ASSERT_EQ(pushes.rows.size(), 4u);
  for (size_t i = 0; i < push_table_columns().size(); ++i) {
    EXPECT_EQ(pushes.header[i], push_table_columns()[i]);
  }
  // Haptic features do not depend on the tracker: equal to the truth.
  const CsvTable truth = read_csv((session / "truth" / "pushes.csv").string());
  for (size_t i = 0; i < pushes.rows.size(); ++i) {
    for (const char* c : {"pk1", "pk2", "pk3", "pk4"}) {
      EXPECT_NEAR(pushes.number(i, pushes.require_column(c)),
                  truth.number(i, truth.require_column(c)), 1e-4)
          << c << " " << i;
    }
    EXPECT_EQ(pushes.rows[i][pushes.require_column("visual_ok")], "1");
    // The tracker's own accuracy is checked elsewhere; here only sanity.
    EXPECT_NEAR(pushes.number(i, pushes.require_column("delta_deg")),
                truth.number(i, truth.require_column("delta_deg")), 0.5);
  }
  const CsvTable track = read_csv((out / "track.csv").string());
  EXPECT_EQ(track.header.size(), 17u);
  EXPECT_EQ(track.header[3], "rx");
  EXPECT_GT(track.rows.size(), 20u);

  const nlohmann::json prov =
      nlohmann::json::parse(test::read_text(out / "provenance.json"));
  EXPECT_EQ(prov["command"], "extract");
  bool found = false;
  for (const auto& input : prov["inputs"]) {
    if (fs::path(input["path"].get<std::string>()).filename() != "biotac.csv")
      continue;
    found = true;
    const FileDigest d = digest_file((session / "biotac.csv").string());
    EXPECT_EQ(input["sha256"], d.sha256);
    EXPECT_EQ(input["size"], d.size);
  }
  EXPECT_TRUE(found);
  EXPECT_EQ(prov["inputs"].size(), 5u);  // yaml, camera, video, biotac, pushes

  // check finds the session from provenance.json; the tracker's errors are
  // printed either way.
  const test::RunResult c = test::run(test::pushlab() + " check " + q(out));
  EXPECT_TRUE(c.exit_code == 0 || c.exit_code == 1) << c.output;
  EXPECT_NE(c.output.find("delta_deg"), std::string::npos) << c.output;
  EXPECT_NE(c.output.find("missing      0 of 4"), std::string::npos)
      << c.output;
}

TEST(Check, PassesAFaithfulExtraction) {
  const fs::path out = faithful_output("check-faithful");
  const test::RunResult r = test::run(test::pushlab() + " check " + q(out));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("result       PASS"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("flips        0"), std::string::npos) << r.output;
}

TEST(Check, ExtractsASessionInMemory) {
  // A session directory holds its own pushes.csv (the push log): check
  // must still take it for a session, extract it and write nothing.
  const fs::path session = small_session();
  size_t files_before = 0, files_after = 0;
  for (const auto& e : fs::recursive_directory_iterator(session)) {
    files_before += e.is_regular_file();
  }
  const test::RunResult r = test::run(test::pushlab() + " check " + q(session));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("missing      0 of 4"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("result       PASS"), std::string::npos) << r.output;
  for (const auto& e : fs::recursive_directory_iterator(session)) {
    files_after += e.is_regular_file();
  }
  EXPECT_EQ(files_after, files_before);
}

TEST(Check, FailsACorruptedExtraction) {
  // delta_deg of push 1 off by 1 degree: p95 over 4 pushes exceeds 0.1.
  const fs::path out = faithful_output("check-corrupt");
  CsvTable t = read_csv((out / "pushes.csv").string());
  const int c = t.require_column("delta_deg");
  t.rows[1][c] = format_number(t.number(1, c) + 1.0);
  test::write_text(out / "pushes.csv", csv_text(t));
  const test::RunResult r = test::run(test::pushlab() + " check " + q(out));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("FAIL: delta_deg"), std::string::npos) << r.output;
  // A looser tolerance accepts it.
  const test::RunResult loose =
      test::run(test::pushlab() + " check " + q(out) + " --tol-delta 1.5");
  EXPECT_EQ(loose.exit_code, 0) << loose.output;
}

TEST(Check, FailsWhenAPushIsMissing) {
  const fs::path out = faithful_output("check-missing");
  std::string text = test::read_text(out / "pushes.csv");
  text = text.substr(0, text.rfind('\n', text.size() - 2) + 1);  // last row
  test::write_text(out / "pushes.csv", text);
  const test::RunResult r = test::run(test::pushlab() + " check " + q(out));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("push 3: no row"), std::string::npos) << r.output;
}

TEST(Check, FlagsFlipsInTheTrack) {
  // One frame of track.csv turned by 10 degrees about x while the truth
  // stays still: two jumps (there and back).
  const fs::path out = faithful_output("check-flip");
  CsvTable t = read_csv((out / "track.csv").string());
  const int rx = t.require_column("rx");
  const size_t row = 3;  // at rest, before the first push
  const Eigen::Vector3d v(t.number(row, rx), t.number(row, rx + 1),
                          t.number(row, rx + 2));
  const Eigen::Vector3d turned =
      rotation_vector(rotation_matrix(v) *
                      rotation_matrix(Eigen::Vector3d(10 * M_PI / 180, 0, 0)));
  for (int k = 0; k < 3; ++k) t.rows[row][rx + k] = format_number(turned[k]);
  test::write_text(out / "track.csv", csv_text(t));
  const test::RunResult r = test::run(test::pushlab() + " check " + q(out));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("flips        2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("FAIL: flips"), std::string::npos) << r.output;
}

TEST(Extract, BadInputExitsTwoNamingTheFile) {
  const fs::path src = small_session();
  // Tag never seen: the manifest asks for an id that is not in the video.
  const fs::path no_tag = test::fresh_dir("extract-no-tag") / "s";
  fs::copy(src, no_tag, fs::copy_options::recursive);
  std::string yaml = test::read_text(no_tag / "session.yaml");
  yaml = std::regex_replace(yaml, std::regex("\n  id: [0-9]+"), "\n  id: 311");
  test::write_text(no_tag / "session.yaml", yaml);
  const fs::path out = test::fresh_dir("extract-no-tag-out") / "out";
  test::write_text(out / "pushes.csv", "old\n");
  test::RunResult r = test::run(test::pushlab() + " extract " + q(no_tag) +
                                " -o " + q(out) + " -q");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("311"), std::string::npos) << r.output;
  // Nothing was replaced.
  EXPECT_EQ(test::read_text(out / "pushes.csv"), "old\n");

  // Calibration for another image size.
  const fs::path bad_cam = test::fresh_dir("extract-bad-cam") / "s";
  fs::copy(src, bad_cam, fs::copy_options::recursive);
  std::string cam = test::read_text(bad_cam / "camera.yaml");
  cam = std::regex_replace(cam, std::regex("image_width: 320"),
                           "image_width: 640");
  test::write_text(bad_cam / "camera.yaml", cam);
  r = test::run(test::pushlab() + " extract " + q(bad_cam) + " -o " + q(out) +
                " -q");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("camera.yaml"), std::string::npos) << r.output;

  // check: a session without truth/, and a directory that is neither.
  const fs::path no_truth = test::fresh_dir("check-no-truth");
  test::write_text(no_truth / "pushes.csv",
                   test::read_text(src / "pushes.csv"));
  r = test::run(test::pushlab() + " check " + q(no_truth) + " --session " +
                q(no_tag.parent_path()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("truth/pushes.csv"), std::string::npos) << r.output;
  r = test::run(test::pushlab() + " check " +
                q(test::fresh_dir("check-empty")));
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

}  // namespace
}  // namespace pushlab
