// Extract on an epoch clock (ROS times: seconds since 1970, ~1.6e9 s): a
// generated session moved by 1581072654.2146 s keeps every time it writes
// (docs/cli.md: CSV numbers in the shortest round-trip form) and gives the
// features of the session on its own clock.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "pushlab/io/csv_reader.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

constexpr double kEpoch = 1581072654.2146;
constexpr double kFps = 30;  // pushlab synth's default

fs::path base_session() {
  return test::generated_session(
      "epoch-base", "repeatability --pushes 2 --resolution 320x240 --seed 5");
}

// %.17g reads back to the same double: the shifted input as pushlab reads it.
std::string exact_text(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

// A table back to CSV text (synth's files have no quoted cells).
std::string csv_text(const CsvTable& t) {
  std::string text;
  auto line = [&text](const std::vector<std::string>& cells) {
    for (size_t i = 0; i < cells.size(); ++i) text += (i ? "," : "") + cells[i];
    text += "\n";
  };
  line(t.header);
  for (const auto& row : t.rows) line(row);
  return text;
}

void shift_column(const fs::path& file, const std::string& column) {
  CsvTable t = read_csv(file.string());
  const int c = t.require_column(column);
  for (size_t r = 0; r < t.rows.size(); ++r) {
    t.rows[r][c] = exact_text(t.number(r, c) + kEpoch);
  }
  test::write_text(file, csv_text(t));
}

// The base session with video, BioTac and push log all moved by kEpoch.
fs::path epoch_session() {
  return test::shared_dir(
      "sessions", "epoch-shifted", "v1", [](const fs::path& dir) {
        fs::copy(base_session(), dir, fs::copy_options::recursive);
        fs::remove(dir / ".done");
        std::string yaml = test::read_text(dir / "session.yaml");
        const std::string from = "start_time: 0\n";
        if (yaml.find(from) == std::string::npos ||
            fs::exists(dir / "video_timestamps.csv")) {
          throw std::runtime_error("synth wrote another kind of clock");
        }
        yaml.replace(yaml.find(from), from.size(),
                     "start_time: " + exact_text(kEpoch) + "\n");
        test::write_text(dir / "session.yaml", yaml);
        shift_column(dir / "biotac.csv", "t");
        shift_column(dir / "pushes.csv", "t_start");
      });
}

// extract's outputs, made once for every test process (ctest runs each test
// on its own).
fs::path extracted(const fs::path& session, const std::string& name) {
  return test::shared_dir(
      "sessions", name, session.string(), [&session](const fs::path& out) {
        const auto r =
            test::run(test::pushlab() + " extract " + test::q(session) +
                      " -q -j 2 -o " + test::q(out));
        // Thrown, not asserted: a failed extract must not be marked made.
        if (r.exit_code != 0) {
          throw std::runtime_error("pushlab extract failed: " + r.output);
        }
      });
}

CsvTable plain(const std::string& file) {
  return read_csv(
      (extracted(base_session(), "epoch-plain-out") / file).string());
}

CsvTable epoch(const std::string& file) {
  return read_csv(
      (extracted(epoch_session(), "epoch-shifted-out") / file).string());
}

TEST(EpochClock, EveryFrameKeepsItsOwnTime) {
  const CsvTable a = plain("track.csv"), b = epoch("track.csv");
  ASSERT_GT(a.rows.size(), 500u);
  ASSERT_EQ(b.rows.size(), a.rows.size());
  const int t = b.require_column("t");
  std::set<double> distinct;
  size_t off = 0;
  std::string first_off;
  for (size_t r = 0; r < b.rows.size(); ++r) {
    // session-format.md: frame i at video.start_time + i / video.fps.
    const double expected = kEpoch + static_cast<double>(r) / kFps;
    if (b.number(r, t) != expected && off++ == 0) {
      first_off = "frame " + std::to_string(r) + ": " + b.rows[r][t] +
                  ", expected " + exact_text(expected);
    }
    distinct.insert(b.number(r, t));
  }
  EXPECT_EQ(off, 0u) << first_off;
  EXPECT_EQ(distinct.size(), b.rows.size());

  const CsvTable s = epoch("signals.csv");
  std::set<double> instants;
  for (size_t r = 0; r < s.rows.size(); ++r) instants.insert(s.number(r, 0));
  EXPECT_GT(s.rows.size(), 900u);
  EXPECT_EQ(instants.size(), s.rows.size());
}

TEST(EpochClock, PushStartsAreTheInputAndFeaturesTheSame) {
  const CsvTable in = read_csv((epoch_session() / "pushes.csv").string());
  const CsvTable a = plain("pushes.csv"), b = epoch("pushes.csv");
  ASSERT_EQ(a.rows.size(), 2u);
  ASSERT_EQ(b.rows.size(), 2u);
  for (size_t r = 0; r < 2; ++r) {
    const int out_t = b.require_column("t_start");
    const int in_t = in.require_column("t_start");
    EXPECT_EQ(b.number(r, out_t), in.number(r, in_t))
        << b.rows[r][out_t] << " for " << in.rows[r][in_t];
  }
  // PDC features come from the BioTac samples in the same windows: equal to
  // rounding. The visual ones pass through the track smoothing, whose local
  // fits take the frames' time differences; at 1.6e9 s a time resolves only
  // 2.4e-7 s (7e-6 of a frame interval), which moves them by ~1e-7.
  const std::pair<const char*, double> features[] = {
      {"pk1", 1e-9},       {"pk2", 1e-9},        {"pk3", 1e-9},
      {"pk4", 1e-9},       {"spring_pdc", 1e-9}, {"vr_x", 1e-6},
      {"vr_y", 1e-6},      {"vr_z", 1e-6},       {"rot_deg", 1e-6},
      {"delta_deg", 1e-6}, {"yaw_deg", 1e-6},    {"pitch_deg", 1e-6},
      {"roll_deg", 1e-6},  {"trans_mm", 1e-6},   {"tracked_frac", 0},
      {"haptic_ok", 0},    {"visual_ok", 0},     {"slip", 0}};
  for (size_t r = 0; r < 2; ++r) {
    EXPECT_EQ(a.number(r, a.require_column("haptic_ok")), 1);
    EXPECT_EQ(a.number(r, a.require_column("visual_ok")), 1);
    for (const auto& [name, rel] : features) {
      const auto x = a.optional_number(r, a.require_column(name));
      const auto y = b.optional_number(r, b.require_column(name));
      ASSERT_EQ(x.has_value(), y.has_value()) << name << " push " << r;
      if (!x) continue;
      EXPECT_NEAR(*y, *x, rel * std::fabs(*x) + 1e-12) << name << " push " << r;
    }
  }
}

TEST(EpochClock, FingerFeaturesTheSame) {
  const CsvTable a = plain("fingers.csv"), b = epoch("fingers.csv");
  ASSERT_GE(a.rows.size(), 6u);
  ASSERT_EQ(b.rows.size(), a.rows.size());
  for (size_t r = 0; r < a.rows.size(); ++r) {
    for (const char* name : {"pdc_0", "pdc_1", "pdc_2", "pdc_3", "pdc_peak"}) {
      const double x = a.number(r, a.require_column(name));
      EXPECT_NEAR(b.number(r, b.require_column(name)), x,
                  1e-9 * std::fabs(x) + 1e-12)
          << name << " row " << r;
    }
    // Relative to t_start: a difference of two epoch times, to 2.4e-7 s.
    EXPECT_NEAR(b.number(r, b.require_column("t_peak")),
                a.number(r, a.require_column("t_peak")), 1e-6);
  }
}

TEST(EpochClock, InfoPrintsTheStartAndFullCoverage) {
  const auto r =
      test::run(test::pushlab() + " info " + test::q(epoch_session()) + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("t_i = 1581072654.2146 + i / 30"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("2 of 2 fully covered"), std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace pushlab
