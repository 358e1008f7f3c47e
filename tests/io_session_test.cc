// Whole sessions through the real binary: `pushlab info` accepts a valid
// session and exits 2 naming file, line or key and what was expected for
// each malformed one (docs/cli.md, docs/session-format.md).

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <sstream>

#include "io_test_session.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/session.h"
#include "pushlab/io/video_source.h"

namespace pushlab {
namespace {

namespace fs = std::filesystem;
using testing::make_session;
using testing::read_text;
using testing::run_pushlab;
using testing::write_text;

TEST(IoSession, InfoAcceptsVideoFileSession) {
  const fs::path dir = make_session("session-avi");
  const auto r = run_pushlab("info '" + dir.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("20 frames, 64x48, 10.000 fps"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("io-test"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("theta_deg   -60 -45"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("8 mm x 2, 12 mm x 1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2 of 3 fully covered"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("push 2 (line 4)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("OpenCV FileStorage form"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("PDC of ff th"), std::string::npos) << r.out;
}

TEST(IoSession, InfoAcceptsImageDirectoryWithTimestampsAndRosCamera) {
  testing::SessionOptions o;
  o.image_dir = true;
  o.timestamps = true;
  o.camera_form = CameraFileForm::kRos;
  const fs::path dir = make_session("session-frames", o);
  const auto r = run_pushlab("info '" + dir.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("image directory"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("from video_timestamps.csv"), std::string::npos);
  EXPECT_NE(r.out.find("ROS camera_info form"), std::string::npos) << r.out;
}

TEST(IoSession, OpenSessionCrossChecksAndStreamsFrames) {
  testing::SessionOptions o;
  o.timestamps = true;
  const fs::path dir = make_session("session-api", o);
  const Session s = open_session(dir.string());
  EXPECT_EQ(s.video.frames, testing::kFrames);
  EXPECT_EQ(s.video.width, testing::kWidth);
  EXPECT_DOUBLE_EQ(s.video.t_first, 0.05);
  EXPECT_DOUBLE_EQ(s.video.t_last, 1.95);
  EXPECT_DOUBLE_EQ(s.t_begin, 0.05);
  EXPECT_DOUBLE_EQ(s.t_end, 1.95);
  ASSERT_EQ(s.coverage.size(), 3u);
  EXPECT_EQ(s.coverage[0].fraction, 1.0);
  EXPECT_NEAR(s.coverage[2].fraction, (1.95 - 1.2) / 1.3, 1e-12);
  EXPECT_FALSE(s.video.broke_off);

  VideoSource video(dir.string(), s.manifest);
  Frame f;
  long n = 0;
  while (video.read(f)) {
    ASSERT_EQ(f.index, n);
    ASSERT_EQ(f.image.type(), CV_8UC1);
    ASSERT_EQ(f.image.cols, testing::kWidth);
    EXPECT_NEAR(f.t, 0.05 + 0.1 * n, 1e-12);
    ++n;
  }
  EXPECT_EQ(n, testing::kFrames);
  EXPECT_EQ(video.frame_count_hint(), testing::kFrames);
  // The bright square moved right by one pixel per frame.
  EXPECT_GT(f.image.at<uint8_t>(18, 4 + 19 + 10), 150);
  EXPECT_LT(f.image.at<uint8_t>(18, 4), 100);
}

// Frames straight from the decoder's buffers (no copy) must stay what they
// were while later frames are decoded, and after the source is gone.
TEST(IoSession, KeptFramesOutliveTheDecoderAndLaterFrames) {
  const fs::path dir = make_session("session-kept", {});
  const Session s = open_session(dir.string());
  std::vector<Frame> kept;
  {
    VideoSource video(dir.string(), s.manifest);
    Frame f;
    while (video.read(f)) kept.push_back(f);
  }
  ASSERT_EQ(kept.size(), static_cast<size_t>(testing::kFrames));
  // MJPEG decodes to full-range luma: the frames after the first (decoded
  // when the source opened) are the decoder's own buffers.
  EXPECT_TRUE(kept.back().pixels_owner != nullptr);
  for (int i = 0; i < testing::kFrames; ++i) {
    const cv::Mat& image = kept[static_cast<size_t>(i)].image;
    ASSERT_EQ(image.type(), CV_8UC1);
    // The square's left edge is at column 4 + i, its right one at 23 + i.
    EXPECT_GT(image.at<uint8_t>(18, 4 + i + 2), 150) << "frame " << i;
    EXPECT_LT(image.at<uint8_t>(18, 4 + i - 3), 100) << "frame " << i;
    EXPECT_GT(image.at<uint8_t>(18, 23 + i - 2), 150) << "frame " << i;
    EXPECT_LT(image.at<uint8_t>(18, 23 + i + 3), 100) << "frame " << i;
  }
}

struct Malformed {
  const char* name;
  testing::SessionOptions options;
  std::function<void(const fs::path&)> mutate;
  std::vector<std::string> expect;  // substrings of the error message
};

// Test names in ctest output instead of bytes.
void PrintTo(const Malformed& m, std::ostream* os) { *os << m.name; }

void replace_in(const fs::path& file, const std::string& from,
                const std::string& to) {
  std::string text = read_text(file);
  const size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from << " not in " << file;
  text.replace(at, from.size(), to);
  write_text(file, text);
}

testing::SessionOptions with_timestamps() {
  testing::SessionOptions o;
  o.timestamps = true;
  return o;
}

// Moves a session's clocks to epoch magnitude (a ROS clock, seconds since
// 1970) by adding 1581072654.2146 s to the chosen files' times, as decimal
// text: every time of the test session has at most 4 decimals, so the sum
// is exact and has the 14 significant digits a double keeps.
struct EpochShift {
  bool video = true, biotac = true, pushes = true;
};

std::string epoch_text(const std::string& seconds) {
  const long long units =
      15810726542146LL + std::llround(std::stod(seconds) * 1e4);
  std::string text =
      fmt::format("{}.{:04d}", units / 10000, static_cast<int>(units % 10000));
  text.erase(text.find_last_not_of('0') + 1);
  if (text.back() == '.') text.pop_back();
  return text;
}

// Column `column` of every data row of a CSV file, shifted.
void shift_column(const fs::path& file, size_t column) {
  std::istringstream in(read_text(file));
  std::string out, line;
  bool header = true;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != '#' && !header) {
      std::vector<std::string> cells;
      std::stringstream row(line);
      for (std::string cell; std::getline(row, cell, ',');)
        cells.push_back(cell);
      cells[column] = epoch_text(cells[column]);
      line = fmt::format("{}", fmt::join(cells, ","));
    } else if (!line.empty() && line[0] != '#') {
      header = false;
    }
    out += line + "\n";
  }
  write_text(file, out);
}

void shift_to_epoch(const fs::path& dir, const EpochShift& shift = {}) {
  if (shift.video) {
    replace_in(dir / "session.yaml", "start_time: 0.05",
               "start_time: " + epoch_text("0.05"));
    if (fs::exists(dir / "video_timestamps.csv"))
      shift_column(dir / "video_timestamps.csv", 1);
  }
  if (shift.biotac) shift_column(dir / "biotac.csv", 0);
  if (shift.pushes) shift_column(dir / "pushes.csv", 1);
}

class IoMalformedSession : public ::testing::TestWithParam<Malformed> {};

TEST_P(IoMalformedSession, InfoExitsTwoNamingTheProblem) {
  const Malformed& c = GetParam();
  const fs::path dir =
      make_session(std::string("malformed-") + c.name, c.options);
  c.mutate(dir);
  const auto r = run_pushlab("info '" + dir.string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  for (const auto& e : c.expect) {
    EXPECT_NE(r.err.find(e), std::string::npos)
        << "stderr: " << r.err << "\nexpected: " << e;
  }
  EXPECT_EQ(r.err.rfind("pushlab: error: ", 0), 0u) << r.err;
  // One line: the first problem only.
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  std::printf("[%s] %s", c.name, r.err.c_str());
}

const Malformed kCases[] = {
    {"pdc-text",
     {},
     [](const fs::path& d) {
       replace_in(d / "biotac.csv", "\n0.05,2005,1805,", "\n0.05,2005,oops,");
     },
     {"biotac.csv:8: column 'ff_pdc': expected a finite number, got 'oops'"}},
    {"pdc-nan",
     {},
     [](const fs::path& d) {
       replace_in(d / "biotac.csv", "\n0.05,2005,1805,", "\n0.05,2005,nan,");
     },
     {"biotac.csv:8: column 'ff_pdc': expected a finite number, got 'nan'"}},
    {"time-backwards",
     {},
     [](const fs::path& d) {
       replace_in(d / "biotac.csv", "\n0.05,", "\n0.035,");
     },
     {"biotac.csv:8: time 0.035 s goes back before the previous sample's "
      "0.04 s (line 7); expected strictly increasing times"}},
    {"time-repeated",
     {},
     [](const fs::path& d) {
       replace_in(d / "biotac.csv", "\n0.05,", "\n0.04,");
     },
     {"biotac.csv:8: time 0.04 s repeats the previous sample's 0.04 s"}},
    {"pushes-missing-column",
     {},
     [](const fs::path& d) {
       replace_in(d / "pushes.csv", "theta_deg", "theta");
     },
     {"pushes.csv:1: missing required column 'theta_deg'"}},
    {"push-finger-absent",
     {},
     [](const fs::path& d) {
       replace_in(d / "session.yaml", "push_finger: ff", "push_finger: mf");
     },
     {"biotac.csv:2: missing column 'mf_pdc' for push_finger mf (PDC columns "
      "present: ff, th)"}},
    {"spring-finger-absent",
     {},
     [](const fs::path& d) {
       replace_in(d / "session.yaml", "push_finger: ff",
                  "push_finger: ff\nspring_finger: rf");
     },
     {"biotac.csv: missing column 'rf_pdc' for spring_finger rf (named by ",
      "session.yaml key 'spring_finger'; PDC columns present: ff, th)"}},
    {"calibration-size",
     {},
     [](const fs::path& d) {
       CameraModel c = testing::test_camera();
       c.width = 640;
       c.height = 480;
       write_camera_model((d / "camera.yaml").string(), c,
                          CameraFileForm::kOpenCv);
     },
     {"camera.yaml: key 'image_width': calibrated image size 640x480 differs "
      "from the video frame size 64x48"}},
    {"video-missing",
     {},
     [](const fs::path& d) { fs::remove(d / "video.avi"); },
     {"video.avi: video not found (session.yaml video.file)"}},
    {"video-unopenable",
     {},
     [](const fs::path& d) { write_text(d / "video.avi", ""); },
     {"video.avi: cannot open the video (OpenCV FFmpeg backend)"}},
    {"video-garbage",
     {},
     [](const fs::path& d) {
       std::string junk = "RIFF\x10\0\0\0AVI LIST";
       for (int i = 0; i < 4000; ++i) junk += static_cast<char>((i * 37) % 251);
       write_text(d / "video.avi", junk);
     },
     {"video.avi: cannot open the video (OpenCV FFmpeg backend)"}},
    {"video-no-frame",
     {},
     [](const fs::path& d) {
       // The AVI header survives, the frame data is cut off.
       const std::string avi = read_text(d / "video.avi");
       write_text(d / "video.avi", avi.substr(0, avi.find("movi") + 4));
     },
     {"video.avi: the video decodes no frame"}},
    {"video-corrupt-frames",
     {},
     [](const fs::path& d) {
       // Every JPEG payload overwritten, chunk headers kept.
       std::string avi = read_text(d / "video.avi");
       size_t i = avi.find("movi") + 4;
       while (i + 8 <= avi.size() && avi.compare(i, 2, "00") == 0) {
         uint32_t size = 0;
         std::memcpy(&size, avi.data() + i + 4, 4);
         for (size_t j = i + 8; j < std::min(avi.size(), i + 8 + size); ++j) {
           avi[j] = static_cast<char>((j * 37) % 251);
         }
         i += 8 + size + (size & 1);
       }
       write_text(d / "video.avi", avi);
     },
     {"video.avi: the video decodes no frame"}},
    {"biotac-empty",
     {},
     [](const fs::path& d) { write_text(d / "biotac.csv", ""); },
     {"biotac.csv: empty file: expected a header line"}},
    {"push-outside",
     {},
     [](const fs::path& d) { replace_in(d / "pushes.csv", "1,0.9,", "1,30,"); },
     {"pushes.csv:3: push 1: window [29.7, 31] s lies outside the recording "
      "[0.05, 1.95] s"}},
    {"manifest-unknown-key",
     {},
     [](const fs::path& d) {
       replace_in(d / "session.yaml", "  size_m:", "  size_mm:");
     },
     {"session.yaml: key 'tag.size_mm': unknown key (allowed here: family, "
      "id, size_m, object_offset_m, bundle)"}},
    {"manifest-syntax",
     {},
     [](const fs::path& d) {
       replace_in(d / "session.yaml", "experiment: multi-direction",
                  "experiment: multi-direction: x");
     },
     {"session.yaml:3: YAML syntax error: illegal map value"}},
    {"manifest-missing",
     {},
     [](const fs::path& d) { fs::remove(d / "session.yaml"); },
     {"session.yaml: missing: a session directory needs a session.yaml"}},
    {"duplicate-push-id",
     {},
     [](const fs::path& d) {
       replace_in(d / "pushes.csv", "\n2,1.5,", "\n0,1.5,");
     },
     {"pushes.csv:4: duplicate push_id 0 (first on line 2); expected unique "
      "push ids"}},
    {"camera-matrix",
     {},
     [](const fs::path& d) {
       CameraModel c = testing::test_camera();
       c.camera_matrix(2, 2) = 2;
       write_camera_model((d / "camera.yaml").string(), c,
                          CameraFileForm::kRos);
     },
     {"camera.yaml: key 'camera_matrix': expected an upper-triangular "
      "intrinsic matrix with last row [0 0 1]"}},
    {"timestamps-not-increasing",
     with_timestamps(),
     [](const fs::path& d) {
       replace_in(d / "video_timestamps.csv", "\n5,0.55\n", "\n5,0.45\n");
     },
     {"video_timestamps.csv:7: column 't': time 0.45 s is not after the "
      "previous frame's 0.45 s; expected strictly increasing times"}},
    {"timestamps-too-few",
     with_timestamps(),
     [](const fs::path& d) {
       replace_in(d / "video_timestamps.csv", "19,1.95\n", "");
     },
     {"video_timestamps.csv: has 19 rows but",
      "has more frames (frame 19 "
      "has no time)"}},
    {"timestamps-too-many",
     with_timestamps(),
     [](const fs::path& d) {
       write_text(d / "video_timestamps.csv",
                  read_text(d / "video_timestamps.csv") + "20,2.05\n");
     },
     {"video_timestamps.csv: has 21 rows but",
      "has 20 frames; expected one "
      "row per frame"}},
    {"pushes-empty",
     {},
     [](const fs::path& d) { write_text(d / "pushes.csv", ""); },
     {"pushes.csv: empty file: expected a header line"}},
    {"clock-offset",
     {},
     [](const fs::path& d) {
       replace_in(d / "session.yaml", "clock_offset_s: 0",
                  "clock_offset_s: 100");
     },
     {"session.yaml: key 'biotac.clock_offset_s': the BioTac log [100, "
      "102.49] s and the video [0.05, 1.95] s do not overlap"}},
    {"clock-offset-epoch",
     {},
     [](const fs::path& d) {
       shift_to_epoch(d, {true, false, false});
     },
     {"session.yaml: key 'biotac.clock_offset_s': the BioTac log [0, 2.49] s "
      "and the video [1581072654.2646, 1581072656.1646] s do not overlap",
      "e.g. biotac.clock_offset_s: 1581072654.2646 (now 0) starts the BioTac "
      "log with the video"}},
    {"push-outside-epoch",
     {},
     [](const fs::path& d) {
       shift_to_epoch(d, {true, true, false});
     },
     {"pushes.csv:2: push 0: window [0.1, 1.4] s lies outside the recording "
      "[1581072654.2646, 1581072656.1646] s (video and BioTac on the session "
      "clock), 1581072652.8646 s before it"}},
    {"time-backwards-epoch",
     {},
     [](const fs::path& d) {
       shift_to_epoch(d);
       replace_in(d / "biotac.csv", "\n1581072654.2646,", "\n1581072654.2496,");
     },
     {"biotac.csv:8: time 1581072654.2496 s goes back before the previous "
      "sample's 1581072654.2546 s (line 7)"}},
    {"timestamps-not-increasing-epoch",
     with_timestamps(),
     [](const fs::path& d) {
       shift_to_epoch(d);
       replace_in(d / "video_timestamps.csv", "\n5,1581072654.7646\n",
                  "\n5,1581072654.6646\n");
     },
     {"video_timestamps.csv:7: column 't': time 1581072654.6646 s is not after "
      "the previous frame's 1581072654.6646 s"}},
    {"tag-size",
     {},
     [](const fs::path& d) {
       replace_in(d / "session.yaml", "size_m: 0.03", "size_m: -0.03");
     },
     {"session.yaml: key 'tag.size_m': expected a positive number, got "
      "'-0.03' (line"}},
    // An undecodable image is a lost frame, not an error:
    // damaged_video_test.cc.
};

INSTANTIATE_TEST_SUITE_P(Io, IoMalformedSession, ::testing::ValuesIn(kCases),
                         [](const auto& info) {
                           std::string n = info.param.name;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

TEST(IoSession, InfoAcceptsSpringFingerWithItsPdcAndGroup) {
  const fs::path dir = make_session("session-spring");
  replace_in(dir / "session.yaml", "push_finger: ff",
             "push_finger: ff\nspring_finger: th\ngroup: box-a");
  const auto r = run_pushlab("info '" + dir.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("push finger ff, spring finger th"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("group         box-a"), std::string::npos) << r.out;
  const Session s = open_session(dir.string());
  EXPECT_EQ(s.manifest.spring_finger, std::optional<std::string>("th"));
  EXPECT_EQ(s.manifest.group, std::optional<std::string>("box-a"));
}

// On an epoch clock every time keeps its digits and a fully covered push
// window is fully covered: the same session as on the relative clock.
TEST(IoSession, InfoOnAnEpochClockMatchesTheRelativeClock) {
  const fs::path dir = make_session("session-epoch", with_timestamps());
  shift_to_epoch(dir);
  const auto r = run_pushlab("info '" + dir.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("2 of 3 fully covered"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("push 2 (line 4): window 1581072655.415 .. "
                       "1581072656.715 s only 57.6% covered"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("video and BioTac both 1581072654.265 .. "
                       "1581072656.165 s"),
            std::string::npos)
      << r.out;
  // Three warnings: the partly covered push 2, and the windows of this
  // compressed session (pushes 0.5 s apart) overlapping, with every digit.
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 3) << r.err;
  EXPECT_NE(r.err.find("pushes.csv:4: push 2's window [1581072655.4146, "
                       "1581072656.7146] s overlaps push 1's "
                       "[1581072654.8146, 1581072656.1146] s (line 3) by 0.7 "
                       "s"),
            std::string::npos)
      << r.err;

  const Session s = open_session(dir.string());
  ASSERT_EQ(s.coverage.size(), 3u);
  EXPECT_EQ(s.coverage[0].fraction, 1.0);
  EXPECT_EQ(s.coverage[1].fraction, 1.0);
  // (1.95 - 1.2) / 1.3 with the ends at the 2.4e-7 s resolution of 1.6e9 s.
  EXPECT_NEAR(s.coverage[2].fraction, (1.95 - 1.2) / 1.3, 1e-6);
  EXPECT_EQ(s.video.t_first, 1581072654.2646);
  EXPECT_EQ(s.video.t_last, 1581072656.1646);

  // Frame times from fps: the start keeps its digits too.
  const fs::path from_fps = make_session("session-epoch-fps");
  shift_to_epoch(from_fps);
  const auto f = run_pushlab("info '" + from_fps.string() + "'");
  ASSERT_EQ(f.exit_code, 0) << f.err;
  EXPECT_NE(f.out.find("t_i = 1581072654.2646 + i / 10"), std::string::npos)
      << f.out;
  EXPECT_NE(f.out.find("2 of 3 fully covered"), std::string::npos) << f.out;
}

TEST(IoSession, MissingDirectoryIsAnErrorNamingIt) {
  const auto r = run_pushlab("info /nonexistent/session/dir");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/nonexistent/session/dir: session directory not "
                       "found"),
            std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace pushlab
