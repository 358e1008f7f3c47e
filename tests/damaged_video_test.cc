// Damaged videos (issue 19, docs/session-format.md "Damaged recordings"):
// frames lost in the middle keep the frames after them at their true times
// and are named and counted; what cannot be read is exit 2 naming the file.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "damaged_session.h"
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

// The shared short session with `video`, and a copy of it to damage at
// ROOT/session (ROOT a fresh directory `name`).
struct DamagedCopy {
  fs::path made, root, session;
};
DamagedCopy damaged_copy(const std::string& video, const std::string& name) {
  DamagedCopy c{test::short_session(video), test::fresh_dir(name), {}};
  c.session = c.root / "session";
  fs::copy(c.made, c.session, fs::copy_options::recursive);
  return c;
}

// The case: 20 kB overwritten in the middle of a 15 fps MJPEG AVI.
// The AVI demuxer resynchronises on the next chunk and counts on; frame
// times come from the index, so every later frame keeps its time.
TEST(DamagedVideo, TwentyKilobytesInTheMiddleOfAnAviLoseFramesNotTime) {
  const auto [made, root, session] = damaged_copy("avi", "damaged-avi");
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
  // temporal smoothing has fewer neighbours, and the gap (0.27 s) starts a
  // smoothing segment, so the 5 frames after it are refined on the full
  // pixel budget (docs/methods.md, "The pixel budget"), which the smoothing
  // carries 5 frames on.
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
    const bool near_gap = frame >= kFirst - 3 && frame < kFirst + 3 + 5 + 5;
    EXPECT_LT(angle_between_deg(row, w), near_gap ? 0.1 : 1e-4) << frame;
    EXPECT_LT(distance_mm(row, w), near_gap ? 0.1 : 1e-6) << frame;
    compared += frame > kFirst;
  }
  EXPECT_GT(compared, frames / 3);
}

// The top-level MP4 box `type`: its offset and size.
std::pair<size_t, size_t> mp4_box(const std::string& mp4, const char* type) {
  for (size_t at = 0; at + 8 <= mp4.size();) {
    const auto* b = reinterpret_cast<const unsigned char*>(mp4.data() + at);
    const size_t size = (size_t{b[0]} << 24) | (size_t{b[1]} << 16) |
                        (size_t{b[2]} << 8) | b[3];
    if (std::memcmp(mp4.data() + at + 4, type, 4) == 0) return {at, size};
    if (size < 8) break;
    at += size;
  }
  return {0, 0};
}

// 20 kB overwritten in the middle of an H.264 MP4's mdat (inside the GOP of
// 4-8 s; B-frames, an IDR frame every 4 s). The decoder drops the frames
// whose slices it cannot parse and conceals the rest of the damage in frame
// 112, which it flags; from the next intra frame (120) on, the pictures are
// the undamaged ones again. Frame 112 and the B-frames 117-118 predicted
// from it are left out (libavcodec 5.1.9 keeps the tag on them, 1.1 deg
// and 2.8-3.3 deg off: poses that look right). Measured: the poses are
// equal to the undamaged extraction's to 1e-8 mm (rotation: the 2e-6 deg
// of acos's rounding) except within a few frames of the damaged stretch,
// where the smoothing had other neighbours.
TEST(DamagedVideo, TwentyKilobytesInTheMiddleOfAnH264MdatLoseFramesNotTime) {
  const auto [made, root, session] = damaged_copy("mp4", "damaged-mdat");
  std::string mp4 = test::read_text(session / "video.mp4");
  const auto [mdat, mdat_size] = mp4_box(mp4, "mdat");
  ASSERT_GT(mdat_size, 100000u);
  const size_t from = mdat + mdat_size / 2;
  for (size_t k = 0; k < 20000; ++k) {
    mp4[from + k] = static_cast<char>((k * 37 + 11) % 256);
  }
  test::write_text(session / "video.mp4", mp4);

  const fs::path whole = root / "whole";
  const fs::path damaged = root / "damaged";
  ASSERT_EQ(test::run(test::pushlab() + " extract -q " + test::q(made) +
                      " -o " + test::q(whole))
                .exit_code,
            0);
  const test::RunResult r =
      test::run(test::pushlab() + " extract " + test::q(session) + " -o " +
                test::q(damaged));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string video = (session / "video.mp4").string();
  const char* lost[] = {
      ": frames 109-119 (t 7.267-7.933 s) lost: 11 frames missing or not "
      "decodable; later frames keep their times",
      ": 3 frames decoded with errors (the decoder concealed damaged data) or "
      "were predicted from such data before the next intra frame; left out: "
      "their pixels are partly the decoder's guesses"};
  for (const char* text : lost) test::expect_has(r, "warning: " + video + text);
  const auto provenance = nlohmann::json::parse(
      test::read_text(damaged / "provenance.json"))["extra"];
  EXPECT_EQ(provenance["frames"], test::kShortFrames - 11);
  EXPECT_EQ(provenance["frames_lost"], 11);

  const auto truth = rows_by_frame(made / "truth" / "frames.csv");
  const auto want = rows_by_frame(whole / "track.csv");
  const auto got = rows_by_frame(damaged / "track.csv");
  EXPECT_EQ(static_cast<long>(got.size()), test::kShortFrames - 11);
  long compared = 0;
  for (const auto& [frame, row] : got) {
    EXPECT_NEAR(std::stod(row[1]), std::stod(truth.at(frame)[1]), 1e-9)
        << frame;
    EXPECT_FALSE(frame >= 109 && frame <= 119) << frame;  // left out
    const auto& w = want.at(frame);
    ASSERT_EQ(row[2], "1") << frame;
    ASSERT_EQ(w[2], "1") << frame;
    // Near the damage the smoothing has other neighbours, and the 0.8 s
    // gap 108-120 starts a smoothing segment: 120 on are refined on the
    // full pixel budget (docs/methods.md, "The pixel budget"), which the
    // smoothing (2.25 frames each side at 15 fps) carries to 126.
    const bool near = frame >= 107 && frame <= 126;
    EXPECT_LT(angle_between_deg(row, w), near ? 0.1 : 1e-4) << frame;
    EXPECT_LT(distance_mm(row, w), near ? 0.05 : 1e-6) << frame;
    compared += frame > 126;
  }
  EXPECT_GT(compared, 75);
}

// Damage in the last GOP: the frames left out after it have no later frame
// whose timestamp makes their gap, and no intra frame ends the damage. They
// are still lost frames, counted and named, and the video is not called cut
// short ("decoding stopped"): the decoder reached its end.
TEST(DamagedVideo, DamageInTheLastGopLosesFramesToTheEnd) {
  const auto [made, root, session] = damaged_copy("mp4", "damaged-mdat-end");
  std::string mp4 = test::read_text(session / "video.mp4");
  const auto [mdat, mdat_size] = mp4_box(mp4, "mdat");
  ASSERT_GT(mdat_size, 100000u);
  // 3 kB at 88 % of the mdat: libavcodec 5.1.9 conceals frame 184, a P-frame
  // of the last GOP (IDR frames at 0, 60, 120, 180).
  const size_t from = mdat + mdat_size - mdat_size * 12 / 100;
  for (size_t k = 0; k < 3000; ++k) {
    mp4[from + k] = static_cast<char>((k * 37 + 11) % 256);
  }
  test::write_text(session / "video.mp4", mp4);
  const fs::path out = root / "damaged";
  const test::RunResult r = test::run(test::pushlab() + " extract " +
                                      test::q(session) + " -o " + test::q(out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("decoding stopped"), std::string::npos) << r.output;
  const std::string video = (session / "video.mp4").string();
  test::expect_has(r, "warning: " + video + ": frames ");
  test::expect_has(r, "frames decoded with errors");
  test::expect_has(r,
                   "(no intra frame came after the damage: it runs to the "
                   "end of the video)");
  const auto provenance =
      nlohmann::json::parse(test::read_text(out / "provenance.json"))["extra"];
  const long frames = provenance["frames"], lost = provenance["frames_lost"];
  EXPECT_GT(lost, 0);
  EXPECT_EQ(frames + lost, test::kShortFrames);  // every frame accounted for
  EXPECT_EQ(static_cast<long>(rows_by_frame(out / "track.csv").size()), frames);
}

// --- The rest of the catalogue: `pushlab info` (one pass over the video)
// on a generated session with one manipulation.

// Runs ffmpeg (quiet, overwriting); true when it succeeded.
bool ffmpeg(const std::string& args) {
  return test::run("ffmpeg -nostdin -v error -y " + args).exit_code == 0;
}

using test::expect_has;
using test::info;
using test::session_copy;
constexpr long kFrames = test::kShortFrames;

TEST(DamagedVideo, CorruptJpegOfOneAviFrameIsThatFrameLost) {
  const fs::path dir = session_copy("avi-one-frame", "avi");
  std::string avi = test::read_text(dir / "video.avi");
  const std::vector<size_t> chunks = avi_frame_chunks(avi);
  ASSERT_EQ(static_cast<long>(chunks.size()), kFrames);
  // Frame 50's JPEG payload overwritten, its chunk header kept.
  const size_t at = chunks[50];
  uint32_t length = 0;
  std::memcpy(&length, avi.data() + at + 4, 4);
  for (size_t j = at + 8; j < at + 8 + length; ++j) {
    avi[j] = static_cast<char>((j * 37) % 251);
  }
  test::write_text(dir / "video.avi", avi);
  const test::RunResult r = info(dir);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  expect_has(r, (dir / "video.avi").string() +
                    ": frame 50 (t 3.333 s) lost: 1 frame missing or not "
                    "decodable; later frames keep their times");
  expect_has(r, "209 frames (1 lost), 320x240, 15.000 fps, 0.000 .. 13.933 s");
}

TEST(DamagedVideo, AviCutMidFrameWarnsWhereDecodingStopped) {
  const fs::path dir = session_copy("avi-cut", "avi");
  const std::string avi = test::read_text(dir / "video.avi");
  const std::vector<size_t> chunks = avi_frame_chunks(avi);
  // In the middle of frame 150's data: frames 0-149 are whole.
  test::write_text(dir / "video.avi", avi.substr(0, chunks[150] + 1000));
  const test::RunResult r = info(dir);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  // The header still announces 210 frames; the MJPEG decoder conceals the
  // missing half of frame 150, so 151 frames decode.
  expect_has(r, (dir / "video.avi").string() +
                    ": decoding stopped after 151 of 210 frames");
  expect_has(r,
             "video.avi (video file): 151 frames of 210 announced (broke "
             "off), 320x240");
}

TEST(DamagedVideo, Mp4CutMidFrameHasNoMoovAndIsExitTwo) {
  const fs::path dir = session_copy("mp4-cut", "mp4");
  const std::string mp4 = test::read_text(dir / "video.mp4");
  ASSERT_GT(mp4.find("moov"), mp4.size() / 2);  // written last
  test::write_text(dir / "video.mp4", mp4.substr(0, mp4.size() / 2));
  const test::RunResult r = info(dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  expect_has(r, "error: " + (dir / "video.mp4").string() +
                    ": no 'moov' box: the MP4's index, which a recorder "
                    "writes when it stops, is missing (a recording cut off?)");
}

TEST(DamagedVideo, Mp4WithoutItsMoovBoxIsExitTwo) {
  const fs::path dir = session_copy("mp4-no-moov", "mp4");
  const std::string mp4 = test::read_text(dir / "video.mp4");
  const size_t box = mp4.find("moov") - 4;
  uint32_t size = 0;
  for (int b = 0; b < 4; ++b) {
    size = size << 8 | static_cast<unsigned char>(mp4[box + b]);
  }
  test::write_text(dir / "video.mp4",
                   mp4.substr(0, box) + mp4.substr(box + size));
  const test::RunResult r = info(dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  expect_has(r, ": no 'moov' box: the MP4's index");
}

TEST(DamagedVideo, FastStartMp4CutMidFrameDecodesUpToTheCut) {
  const fs::path dir = session_copy("mp4-faststart-cut", "mp4");
  const fs::path faststart = dir / "faststart.mp4";
  ASSERT_TRUE(ffmpeg("-i " + test::q(dir / "video.mp4") +
                     " -c copy -movflags +faststart " + test::q(faststart)));
  const std::string mp4 = test::read_text(faststart);
  ASSERT_LT(mp4.find("moov"), mp4.find("mdat"));  // the index first
  fs::remove(faststart);
  test::write_text(dir / "video.mp4", mp4.substr(0, mp4.size() * 6 / 10));
  const test::RunResult r = info(dir);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  expect_has(r, (dir / "video.mp4").string() + ": decoding stopped after ");
  expect_has(r, " of 210 frames");
  expect_has(r, "announced (broke off)");
}

TEST(DamagedVideo, NoVideoStreamIsExitTwo) {
  const fs::path dir = session_copy("mp4-zero-frames", "mp4");
  ASSERT_TRUE(ffmpeg("-i " + test::q(dir / "video.mp4") +
                     " -frames:v 0 -c copy " + test::q(dir / "empty.mp4")));
  fs::rename(dir / "empty.mp4", dir / "video.mp4");
  const test::RunResult r = info(dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  expect_has(r, "error: " + (dir / "video.mp4").string() +
                    ": the file holds no video stream; expected a recording "
                    "with at least one frame");
}

// The generated mp4 re-encoded losslessly to pix_fmt and extracted beside
// its source: every frame tracked as in the source, its pose within
// max_deg and max_mm, and nothing lost or numbered without timestamps.
void expect_reencoding_tracks_as_source(const std::string& pix_fmt,
                                        double max_deg, double max_mm) {
  const fs::path dir = session_copy("mp4-" + pix_fmt, "mp4");
  const fs::path source = dir.parent_path() / "source";
  fs::copy(dir, source, fs::copy_options::recursive);
  ASSERT_TRUE(ffmpeg("-i " + test::q(source / "video.mp4") +
                     " -c:v libx264 -qp 0 -pix_fmt " + pix_fmt + " " +
                     test::q(dir / "video.mp4")));
  const fs::path a = dir.parent_path() / "a", b = dir.parent_path() / "b";
  const auto ra = test::run(test::pushlab() + " extract -q " + test::q(source) +
                            " -o " + test::q(a));
  const auto rb = test::run(test::pushlab() + " extract " + test::q(dir) +
                            " -o " + test::q(b));
  ASSERT_EQ(ra.exit_code, 0) << ra.output;
  ASSERT_EQ(rb.exit_code, 0) << rb.output;
  EXPECT_EQ(rb.output.find("lost"), std::string::npos) << rb.output;
  EXPECT_EQ(rb.output.find("timestamp"), std::string::npos) << rb.output;
  const auto want = rows_by_frame(a / "track.csv");
  const auto got = rows_by_frame(b / "track.csv");
  ASSERT_EQ(got.size(), static_cast<size_t>(kFrames));
  for (const auto& [frame, row] : got) {
    ASSERT_EQ(row[2], want.at(frame)[2]) << frame;
    if (row[2] != "1") continue;
    EXPECT_LT(angle_between_deg(row, want.at(frame)), max_deg) << frame;
    EXPECT_LT(distance_mm(row, want.at(frame)), max_mm) << frame;
  }
}

// Lossless 10-bit: luma y becomes 4y, which the decoder scales back (it
// went to OpenCV's BGR path before, which numbered the two frames flushed
// from the decoder without timestamps); the track is the 8-bit one's.
TEST(DamagedVideo, TenBitVideoTracksAsItsEightBitSource) {
  expect_reencoding_tracks_as_source("yuv420p10le", 1e-4, 1e-6);
}

// 4:4:4 chroma: the luma plane is read as for 4:2:0; ffmpeg's conversion
// rounds luma by a level here and there, so the poses agree to a fraction
// of their noise.
TEST(DamagedVideo, FourFourFourVideoTracksAsItsSource) {
  expect_reencoding_tracks_as_source("yuv444p", 0.1, 0.05);
}

TEST(DamagedVideo, RotationMetadataIsIgnoredWithAWarning) {
  const fs::path dir = session_copy("mp4-rotated", "mp4");
  ASSERT_TRUE(ffmpeg("-i " + test::q(dir / "video.mp4") +
                     " -c copy -metadata:s:v:0 rotate=90 " +
                     test::q(dir / "rotated.mp4")));
  fs::rename(dir / "rotated.mp4", dir / "video.mp4");
  const test::RunResult r = info(dir);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  expect_has(r, (dir / "video.mp4").string() +
                    ": rotation metadata (90 deg) ignored: frames are used "
                    "as stored (320x240)");
  expect_has(r, "210 frames, 320x240");
}

TEST(DamagedVideo, UnreadableImageIsALostFrame) {
  const fs::path dir = session_copy("image-unreadable", "frames");
  test::write_text(dir / "frames" / "frame_000007.png", "not a png");
  const test::RunResult r = info(dir);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  expect_has(r, (dir / "frames" / "frame_000007.png").string() +
                    ": cannot decode the image: frame 7 (t 0.467 s) lost");
  expect_has(r, "209 frames (1 lost), 320x240");
}

TEST(DamagedVideo, ImageOfAnotherSizeIsALostFrame) {
  const fs::path dir = session_copy("image-size", "frames");
  const fs::path png = dir / "frames" / "frame_000120.png";
  ASSERT_TRUE(ffmpeg("-i " + test::q(png) + " -vf scale=160:120 " +
                     test::q(dir / "small.png")));
  fs::rename(dir / "small.png", png);
  const test::RunResult r = info(dir);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  expect_has(r, png.string() +
                    ": frame size 160x120 differs from the first frame's "
                    "320x240: frame 120 (t 8.000 s) lost");
  expect_has(r, "209 frames (1 lost), 320x240");
}

TEST(DamagedVideo, NoImageDecodesIsExitTwo) {
  const fs::path dir = session_copy("image-none", "frames");
  for (const auto& e : fs::directory_iterator(dir / "frames")) {
    test::write_text(e.path(), "x");
  }
  const test::RunResult r = info(dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  expect_has(r, "error: " + (dir / "frames").string() +
                    ": none of the 210 images decodes");
}

// The disk fills while synth writes the video (files of at most 100 x 512
// bytes, SIGXFSZ ignored so the write fails with EFBIG): exit 2 naming the
// file under its final name, and nothing left behind.
TEST(DamagedVideo, DiskFullWhileWritingAVideoIsExitTwoLeavingNothing) {
  const fs::path root = test::fresh_dir("damaged-disk-full");
  const test::RunResult r =
      test::run("ulimit -f 100; trap '' XFSZ; " + test::pushlab() + " synth " +
                test::kShortSession + " -q -j 1 -o " + test::q(root / "s"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  expect_has(r, "error: " + (root / "s" / "video.mp4").string() +
                    ": cannot write (writing a packet: File too large); "
                    "nothing replaced");
  EXPECT_TRUE(fs::is_empty(root)) << r.output;
}

// synth ARGS with files of at most BLOCKS x 512 bytes (SIGXFSZ ignored, so
// that the write fails with EFBIG): exit 2, `message` after OUT/FILE (the
// final name), and nothing left under OUT or beside it.
void expect_synth_disk_full(const std::string& name, int blocks,
                            const std::string& args, const std::string& file,
                            const std::string& message) {
  const fs::path root = test::fresh_dir("damaged-disk-full-" + name);
  const test::RunResult r = test::run(
      fmt::format("ulimit -f {}; trap '' XFSZ; ", blocks) + test::pushlab() +
      " synth " + args + " -q -j 1 -o " + test::q(root / "s"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  expect_has(r, "error: " + (root / "s" / file).string() + message);
  EXPECT_TRUE(fs::is_empty(root)) << r.output;
}

// OpenCV's AVI writer does not report the failed writes: the file's RIFF
// chunks must end where it ends.
TEST(DamagedVideo, DiskFullWhileWritingAnAviIsExitTwoLeavingNothing) {
  expect_synth_disk_full(
      "avi", 100, std::string(test::kShortSession) + " --video avi",
      "video.avi",
      ": cannot write (its 51200 bytes do not end where its RIFF headers "
      "say, at 8: cut short by a full disk or a file size limit?); nothing "
      "replaced");
}

// At 640x480 frame 0 (~70 kB) is the first file too large (biotac.csv,
// ~46 kB, fits).
TEST(DamagedVideo, DiskFullWhileWritingPngFramesIsExitTwoLeavingNothing) {
  expect_synth_disk_full(
      "png", 100,
      "multi-distance --pushes 2 --duration-scale 0.5 --fps 15 --resolution "
      "640x480 --seed 1 --video frames",
      "frames/frame_000000.png",
      ": cannot write (File too large); nothing replaced");
}

// rosbag's writer throws from its destructor when it cannot flush (once
// std::terminate, exit 134 and the staging directory left behind).
TEST(DamagedVideo, DiskFullWhileWritingABagIsExitTwoLeavingNothing) {
  expect_synth_disk_full(
      "bag", 100, std::string(test::kShortSession) + " --format bag",
      "session.bag",
      ": cannot write topic /camera/image_raw: Problem writing data to disk; "
      "nothing replaced");
}

// An undamaged bag topic: its frames are numbered as read, none lost and
// no break (the frame numbering of files must not apply to it).
TEST(DamagedVideo, UndamagedBagTopicHasNothingLost) {
  const fs::path made = test::generated_session(
      "damaged-bag", std::string(test::kShortSession) + " --format bag");
  const test::RunResult r = info(made);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("warning"), std::string::npos) << r.output;
  expect_has(r, "(bag topic): 210 frames, 320x240");
}

}  // namespace
}  // namespace pushlab
