// Damaged videos (issue 19, docs/session-format.md "Damaged recordings"):
// frames lost in the middle keep the frames after them at their true times
// and are named and counted; what cannot be read is exit 2 naming the file.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "pushlab/io/csv_reader.h"
#include "pushlab/io/frame_numbering.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

TEST(FrameNumbering, TimestampsOnTheGridLeaveAGapWhereFramesAreMissing) {
  FrameNumbering n(15);
  EXPECT_EQ(n.next(0.0), 0);
  EXPECT_EQ(n.next(1 / 15.0), 1);
  EXPECT_EQ(n.next(5 / 15.0), 5);  // frames 2, 3, 4 lost
  EXPECT_EQ(n.next(6 / 15.0), 6);
  ASSERT_EQ(n.gaps().size(), 1u);
  EXPECT_EQ(n.gaps()[0].first, 2);
  EXPECT_EQ(n.gaps()[0].count, 3);
  EXPECT_EQ(n.lost(), 3);
  EXPECT_EQ(n.untimed(), 0);
  EXPECT_EQ(n.off_grid(), 0);
  const auto w =
      numbering_warnings("v.avi", n, [](long i) { return i / 15.0; });
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0],
            "v.avi: frames 2-4 (t 0.133-0.267 s) lost: 3 frames missing or "
            "not decodable; later frames keep their times");
}

TEST(FrameNumbering, FramesWithoutUsableTimestampsAreNumberedAsDecoded) {
  FrameNumbering n(30);
  EXPECT_EQ(n.next(0.0), 0);
  EXPECT_EQ(n.next(std::nullopt), 1);
  EXPECT_EQ(n.next(0.0), 2);  // not after frame 1's: as decoded
  EXPECT_EQ(n.next(3 / 30.0), 3);
  EXPECT_EQ(n.lost(), 0);
  EXPECT_EQ(n.untimed(), 2);
  const auto w =
      numbering_warnings("v.mp4", n, [](long i) { return i / 30.0; });
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0],
            "v.mp4: 2 frames have no container timestamp after the previous "
            "frame's: numbered as decoded, which assumes no frame was lost "
            "before them");
  FrameNumbering none(0);  // no frame rate: everything as decoded
  EXPECT_EQ(none.next(0.5), 0);
  EXPECT_EQ(none.next(0.9), 1);
  EXPECT_EQ(none.untimed(), 2);
}

TEST(FrameNumbering, OffGridTimestampsAreCountedAsVariableFrameRate) {
  FrameNumbering n(10);
  EXPECT_EQ(n.next(0.0), 0);
  EXPECT_EQ(n.next(0.14), 1);  // 1.4 frames: nearest 1, off the grid
  EXPECT_EQ(n.next(0.2), 2);
  EXPECT_EQ(n.off_grid(), 1);
  const auto w =
      numbering_warnings("v.mkv", n, [](long i) { return i / 10.0; });
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("1 frames' timestamps lie off the 10 fps frame grid"),
            std::string::npos);
}

TEST(FrameNumbering, SkippedFramesJoinOneGap) {
  FrameNumbering n;
  EXPECT_EQ(n.next_in_order(), 0);
  n.skip();
  n.skip();
  EXPECT_EQ(n.next_in_order(), 3);
  ASSERT_EQ(n.gaps().size(), 1u);
  EXPECT_EQ(n.gaps()[0].first, 1);
  EXPECT_EQ(n.gaps()[0].count, 2);
}

// Offsets of the video chunk headers ("00dc", then the length) in an AVI's
// movi list, in file order: frame k is the k-th.
std::vector<size_t> avi_frame_chunks(const std::string& avi) {
  std::vector<size_t> chunks;
  size_t at = avi.find("movi");
  if (at == std::string::npos) return chunks;
  at += 4;
  while (at + 8 <= avi.size()) {
    const std::string id = avi.substr(at, 4);
    uint32_t length = 0;
    for (int b = 3; b >= 0; --b) {
      length = length << 8 | static_cast<unsigned char>(avi[at + 4 + b]);
    }
    if (id == "idx1") break;
    if (id == "00dc") chunks.push_back(at);
    at += 8 + length + (length & 1);
  }
  return chunks;
}

std::map<long, std::vector<std::string>> rows_by_frame(const fs::path& csv) {
  const CsvTable t = read_csv(csv.string());
  std::map<long, std::vector<std::string>> rows;
  for (size_t r = 0; r < t.rows.size(); ++r) {
    rows[std::stol(t.rows[r][0])] = t.rows[r];
  }
  return rows;
}

// The angle between two rotation vectors' rotations (deg).
double angle_between_deg(const std::vector<std::string>& a,
                         const std::vector<std::string>& b) {
  auto quaternion = [](const std::vector<std::string>& row) {
    const double x = std::stod(row[3]), y = std::stod(row[4]),
                 z = std::stod(row[5]);
    const double th = std::sqrt(x * x + y * y + z * z);
    const double s = th < 1e-15 ? 0.5 : std::sin(th / 2) / th;
    return std::array<double, 4>{std::cos(th / 2), x * s, y * s, z * s};
  };
  const auto p = quaternion(a), q = quaternion(b);
  double dot = 0;
  for (int k = 0; k < 4; ++k) dot += p[k] * q[k];
  return 2 * std::acos(std::min(1.0, std::abs(dot))) * 180 / M_PI;
}

double distance_mm(const std::vector<std::string>& a,
                   const std::vector<std::string>& b) {
  double d2 = 0;
  for (int k = 6; k < 9; ++k) {
    d2 += std::pow(std::stod(a[k]) - std::stod(b[k]), 2);
  }
  return 1000 * std::sqrt(d2);
}

// The case: 20 kB overwritten in the middle of a 15 fps MJPEG AVI.
// The AVI demuxer resynchronises on the next chunk and counts on; frame
// times come from the index, so every later frame keeps its time.
TEST(DamagedVideo, TwentyKilobytesInTheMiddleOfAnAviLoseFramesNotTime) {
  const fs::path made = test::generated_session(
      "damaged-avi",
      "multi-distance --pushes 2 --duration-scale 0.5 --fps 15 "
      "--resolution 320x240 --video avi --seed 1");
  const fs::path root = test::fresh_dir("damaged-avi");
  const fs::path session = root / "session";
  fs::copy(made, session, fs::copy_options::recursive);
  std::string avi = test::read_text(session / "video.avi");
  const std::vector<size_t> chunks = avi_frame_chunks(avi);
  const long frames = static_cast<long>(
      read_csv((made / "truth" / "frames.csv").string()).rows.size());
  ASSERT_EQ(static_cast<long>(chunks.size()), frames);
  // From frame 100's chunk header on: the headers of frames 100-102 are
  // overwritten, frame 103's lies after the damage.
  constexpr long kFirst = 100;
  const size_t from = chunks[kFirst];
  constexpr size_t kDamage = 20000;
  ASSERT_LT(chunks[kFirst + 2], from + kDamage);
  ASSERT_GT(chunks[kFirst + 3], from + kDamage);
  for (size_t k = 0; k < kDamage; ++k) {
    avi[from + k] = static_cast<char>((k * 37 + 11) % 256);
  }
  test::write_text(session / "video.avi", avi);

  const fs::path whole = root / "whole";
  const fs::path damaged = root / "damaged";
  const test::RunResult a = test::run(test::pushlab() + " extract " +
                                      test::q(made) + " -o " + test::q(whole));
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const test::RunResult b =
      test::run(test::pushlab() + " extract " + test::q(session) + " -o " +
                test::q(damaged));
  ASSERT_EQ(b.exit_code, 0) << b.output;
  EXPECT_NE(b.output.find(
                "warning: " + (session / "video.avi").string() +
                ": frames 100-102 (t 6.667-6.800 s) lost: 3 frames missing or "
                "not decodable; later frames keep their times"),
            std::string::npos)
      << b.output;
  EXPECT_EQ(b.output.find("decoding stopped"), std::string::npos) << b.output;
  const auto provenance = nlohmann::json::parse(
      test::read_text(damaged / "provenance.json"))["extra"];
  EXPECT_EQ(provenance["frames"], frames - 3);
  EXPECT_EQ(provenance["frames_lost"], 3);

  // Every frame after the gap has its true time (truth/frames.csv) and the
  // pose of the undamaged extraction at that time; next to the gap the
  // temporal smoothing has fewer neighbours.
  const auto truth = rows_by_frame(made / "truth" / "frames.csv");
  const auto want = rows_by_frame(whole / "track.csv");
  const auto got = rows_by_frame(damaged / "track.csv");
  EXPECT_EQ(static_cast<long>(got.size()), frames - 3);
  long compared = 0;
  for (const auto& [frame, row] : got) {
    EXPECT_FALSE(frame >= kFirst && frame < kFirst + 3) << frame;
    EXPECT_NEAR(std::stod(row[1]), std::stod(truth.at(frame)[1]), 1e-9)
        << frame;
    const auto& w = want.at(frame);
    ASSERT_EQ(row[2], w[2]) << frame;  // detected
    if (row[2] != "1") continue;
    const bool near_gap = frame >= kFirst - 3 && frame < kFirst + 6;
    EXPECT_LT(angle_between_deg(row, w), near_gap ? 0.1 : 1e-4) << frame;
    EXPECT_LT(distance_mm(row, w), near_gap ? 0.1 : 1e-6) << frame;
    compared += frame > kFirst;
  }
  EXPECT_GT(compared, frames / 3);
}

}  // namespace
}  // namespace pushlab
