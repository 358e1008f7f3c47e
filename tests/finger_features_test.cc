// lib/features: every finger's features (fingers.csv, spring_pdc), the
// per-push series and the session signals (docs/methods.md section 1) on a
// hand-made 100 Hz BioTac log with piecewise-linear PDC and a hand-made
// track, against values worked out by hand.
#include "pushlab/features/finger_features.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <sstream>

#include "pushlab/features/finger_tables.h"
#include "pushlab/features/push_features.h"
#include "pushlab/features/push_series.h"

namespace pushlab {
namespace {

constexpr double kT0 = 2.0;  // the push of the ramp log

// PDC of each finger as a function of tau = t - kT0 (counts):
//   ff (push)   1800 + 10 tau after t0: zeroed 10 tau, rising to the end
//   th          2000 - 4 tau after t0: falling, the largest magnitude last
//   rf (spring) 1900 + a trapezoid 0 -> 40 (tau 1..3) -> 40 -> 0 (tau 5..7)
//   lf          1950, constant
double ramp_pdc(const std::string& finger, double t) {
  const double tau = t - kT0;
  const double after = std::max(tau, 0.0);
  if (finger == "ff") return 1800 + 10 * after;
  if (finger == "th") return 2000 - 4 * after;
  if (finger == "rf") {
    double up = 0;
    if (tau >= 1 && tau < 3) up = 20 * (tau - 1);
    if (tau >= 3 && tau < 5) up = 40;
    if (tau >= 5 && tau < 7) up = 40 - 20 * (tau - 5);
    return 1900 + up;
  }
  return 1950;
}

// Samples at i / 100 s for t in [0, t_end], except inside `gap` (open).
BiotacLog make_log(const std::function<double(const std::string&, double)>& pdc,
                   double t_end, std::pair<double, double> gap = {-1, -1}) {
  BiotacLog log;
  log.file = "hand-made biotac.csv";
  for (int i = 0; i / 100.0 <= t_end + 1e-9; ++i) {
    const double t = i / 100.0;
    if (t > gap.first && t < gap.second) continue;
    log.t.push_back(t);
    for (const char* f : {"th", "ff", "rf", "lf"}) {
      log.pdc[f].push_back(pdc(f, t));
    }
  }
  return log;
}

SessionManifest make_manifest(bool spring) {
  SessionManifest m;
  m.name = "hand";
  m.experiment = "hybrid-distance";
  m.manipulation = "yaw";
  m.push_finger = "ff";
  if (spring) m.spring_finger = "rf";
  return m;  // the thesis timing: baseline [-0.3, 0], samples 0 1.7 3.5 7
}

PushLog make_pushes(const std::vector<double>& starts) {
  PushLog log;
  log.file = "hand-made pushes.csv";
  for (size_t i = 0; i < starts.size(); ++i) {
    PushCommand p;
    p.push_id = static_cast<long long>(i);
    p.t_start = starts[i];
    p.distance_mm = 8;
    log.pushes.push_back(p);
  }
  return log;
}

const FingerFeatures& finger(const PushFeatures& push, const std::string& f) {
  const FingerFeatures* found = find_finger(push, f);
  if (!found) throw std::runtime_error("no finger " + f);
  return *found;
}

void expect_values(const FingerFeatures& f, std::array<double, 4> pdc,
                   double peak, double t_peak) {
  for (int k = 0; k < 4; ++k) {
    ASSERT_TRUE(f.pdc[k]) << f.finger << " pdc_" << k;
    EXPECT_NEAR(*f.pdc[k], pdc[k], 1e-9) << f.finger << " pdc_" << k;
  }
  ASSERT_TRUE(f.pdc_peak) << f.finger;
  EXPECT_NEAR(*f.pdc_peak, peak, 1e-9) << f.finger;
  EXPECT_NEAR(*f.t_peak, t_peak, 1e-9) << f.finger;
}

// A row of `csv` whose leading cells are `key` (text), its other cells equal
// to `values` as numbers (1e-9 relative; empty for a missing value): the
// CSV writes shortest round-trip digits, so 0.12 may read 0.12000000000011.
void expect_row(const std::string& csv, const std::vector<std::string>& key,
                const std::vector<std::string>& values) {
  std::istringstream in(csv);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream cs(line);
    std::string cell;
    while (std::getline(cs, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    const auto same = [](const std::string& a, const std::string& b) {
      if (a == b) return true;
      char* end_a = nullptr;
      char* end_b = nullptr;
      const double x = std::strtod(a.c_str(), &end_a);
      const double y = std::strtod(b.c_str(), &end_b);
      return !a.empty() && !b.empty() && *end_a == 0 && *end_b == 0 &&
             std::fabs(x - y) <= 1e-9 * std::max(1.0, std::fabs(y));
    };
    if (cells.size() != key.size() + values.size() ||
        !std::equal(key.begin(), key.end(), cells.begin(), same)) {
      continue;
    }
    for (size_t i = 0; i < values.size(); ++i) {
      const std::string& got = cells[key.size() + i];
      if (values[i].empty() || got.empty()) {
        EXPECT_EQ(got, values[i]) << line;
      } else {
        const double want = std::stod(values[i]);
        EXPECT_NEAR(std::stod(got), want, 1e-9 * std::max(1.0, std::fabs(want)))
            << line;
      }
    }
    return;
  }
  ADD_FAILURE() << "no row starting with " << key.front() << " in\n" << csv;
}

TEST(FingerFeatures, RampsGiveTheirSamplesAndPeaksInFingerOrder) {
  const BiotacLog log = make_log(ramp_pdc, 12.0);
  const SessionFeatures s = compute_session_features(
      make_manifest(true), log, make_pushes({kT0}), Track{});
  ASSERT_EQ(s.pushes.size(), 1u);
  const PushFeatures& p = s.pushes[0];
  // The log's fingers in th ff mf rf lf order (no mf column), with roles.
  ASSERT_EQ(p.fingers.size(), 4u);
  const char* order[] = {"th", "ff", "rf", "lf"};
  const char* roles[] = {"other", "push", "spring", "other"};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(p.fingers[i].finger, order[i]);
    EXPECT_EQ(p.fingers[i].role, roles[i]);
  }
  // pdc_0: the +-25 ms mean straddles the kink at t0, samples tau = -0.02 ..
  // 0.02: ff (0 + 0 + 0 + 0.1 + 0.2) / 5 = 0.06, th -(0.04 + 0.08) / 5.
  // Elsewhere the ramps are linear over +-25 ms and the mean is the value.
  expect_values(finger(p, "ff"), {0.06, 17, 35, 70}, 70, 7);
  expect_values(finger(p, "th"), {-0.024, -6.8, -14, -28}, -28, 7);
  // rf at tau 7: (0.4 + 0.2 + 0 + 0 + 0) / 5 = 0.12. Its plateau of 40 is
  // first reached by the +-25 ms mean at tau = 3.02 (samples 3.00 .. 3.04).
  expect_values(finger(p, "rf"), {0, 14, 40, 0.12}, 40, 3.02);
  // A flat finger: every value 0, the first sample of the window wins.
  expect_values(finger(p, "lf"), {0, 0, 0, 0}, 0, 0);
  EXPECT_NEAR(*finger(p, "ff").baseline, 1800, 1e-9);
  // The push finger's instants are the haptic features' p(s_i).
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(finger(p, "ff").pdc[k], p.haptic.p[k]) << k;
  }
}

TEST(FingerFeatures, GapsAndTheLogsEndLeaveValuesEmpty) {
  // ff = 1800 + 10 t, samples missing over (13.0, 13.2): a 0.2 s gap.
  auto line = [](const std::string& f, double t) {
    return f == "ff" ? 1800 + 10 * t : 1950.0;
  };
  const BiotacLog log = make_log(line, 20.0, {13.0, 13.2});
  const SessionFeatures s = compute_session_features(
      make_manifest(false), log, make_pushes({10.0, 11.4, 13.15, 18.0, 30.0}),
      Track{});
  ASSERT_EQ(s.pushes.size(), 5u);
  // Baseline = the ramp's mean over [t0 - 0.3, t0] = value at t0 - 0.15:
  // zeroed p(s) = 1.5 + 10 s.
  const FingerFeatures& a = finger(s.pushes[0], "ff");
  ASSERT_TRUE(a.pdc[0] && a.pdc[1] && a.pdc[2] && a.pdc[3]);
  EXPECT_NEAR(*a.pdc[0], 1.5, 1e-9);
  EXPECT_NEAR(*a.pdc[1], 18.5, 1e-9);
  EXPECT_NEAR(*a.pdc[2], 36.5, 1e-9);
  EXPECT_NEAR(*a.pdc[3], 71.5, 1e-9);
  // The window [10, 17] holds the gap: no peak.
  EXPECT_FALSE(a.pdc_peak);
  EXPECT_FALSE(a.t_peak);
  // t0 + 1.7 = 13.1 lies in the gap: that instant is empty, not the others.
  const FingerFeatures& b = finger(s.pushes[1], "ff");
  EXPECT_FALSE(b.pdc[1]);
  EXPECT_NEAR(*b.pdc[0], 1.5, 1e-9);
  EXPECT_NEAR(*b.pdc[3], 71.5, 1e-9);
  EXPECT_FALSE(b.pdc_peak);
  // The baseline window [12.85, 13.15] ends 0.15 s after its last sample.
  const FingerFeatures& c = finger(s.pushes[2], "ff");
  EXPECT_FALSE(c.baseline);
  for (int k = 0; k < 4; ++k) EXPECT_FALSE(c.pdc[k]) << k;
  EXPECT_FALSE(c.pdc_peak);
  // The window [18, 25] runs past the log's end at 20 s.
  const FingerFeatures& d = finger(s.pushes[3], "ff");
  EXPECT_NEAR(*d.pdc[1], 18.5, 1e-9);
  EXPECT_FALSE(d.pdc[2]);
  EXPECT_FALSE(d.pdc[3]);
  EXPECT_FALSE(d.pdc_peak);
  // Wholly outside the log.
  const FingerFeatures& e = finger(s.pushes[4], "lf");
  EXPECT_FALSE(e.baseline);
  EXPECT_FALSE(e.pdc_peak);
  // No spring finger: no spring_pdc column.
  EXPECT_EQ(push_table_csv(s).find("spring_pdc"), std::string::npos);
}

TEST(FingerTables, FingersCsvAndSpringPdcAfterSlip) {
  const BiotacLog log = make_log(ramp_pdc, 12.0);
  const SessionFeatures s = compute_session_features(
      make_manifest(true), log, make_pushes({kT0}), Track{});
  const std::string fingers = finger_table_csv(s);
  EXPECT_EQ(fingers.substr(0, fingers.find('\n')),
            "session,push_id,finger,role,pdc_0,pdc_1,pdc_2,pdc_3,pdc_peak,"
            "t_peak");
  expect_row(fingers, {"hand", "0", "rf", "spring"},
             {"0", "14", "40", "0.12", "40", "3.02"});
  EXPECT_NE(fingers.find("\nhand,0,lf,other,0,0,0,0,0,0\n"), std::string::npos)
      << fingers;
  const std::string pushes = push_table_csv(s);
  const std::string header = pushes.substr(0, pushes.find('\n'));
  EXPECT_NE(header.find(",trans_sd_mm,spring_pdc,reason,repeat,label"),
            std::string::npos)
      << header;
  // haptic_ok 1, visual_ok 0 (no track), slip and the six sd empty,
  // spring_pdc = rf's peak, the reason that there is no video.
  EXPECT_NE(pushes.find(",1,0,,,,,,,,40,visual: window past the recording (no "
                        "video frame in it),,\n"),
            std::string::npos)
      << pushes;
}

Eigen::Matrix3d rot_z(double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

// 10 fps over [0, t_end]: at rest in `start` until t0, then turning about the
// object's z axis at 2 deg/s; untracked in (6.0, 6.5).
Track turning_track(const Eigen::Matrix3d& start, double t_end) {
  Track track;
  for (long i = 0; i / 10.0 <= t_end + 1e-9; ++i) {
    TrackedFrame f;
    f.frame = i;
    f.t = i / 10.0;
    f.detected = !(f.t > 6.0 + 1e-9 && f.t < 6.5 - 1e-9);
    f.rotation = start * rot_z(2.0 * M_PI / 180 * std::max(f.t - kT0, 0.0));
    track.frames.push_back(f);
  }
  return track;
}

TEST(PushSeries, GridEndpointsZeroedFingersAndAttitude) {
  const BiotacLog log = make_log(ramp_pdc, 12.0);
  const SessionManifest m = make_manifest(true);
  const Eigen::Matrix3d start =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, -2, 0.5).normalized())
          .toRotationMatrix();
  const Track track = turning_track(start, 12.5);
  const SessionFeatures f =
      compute_session_features(m, log, make_pushes({kT0}), track);
  const SessionSeries s = compute_session_series(m, log, track, f);
  EXPECT_EQ(s.fingers, (std::vector<std::string>{"th", "ff", "rf", "lf"}));

  // t_rel = k / 50 from -0.3 - 0.7 = -1 to 7 + 2 = 9 s: 501 rows.
  ASSERT_EQ(s.pushes.size(), 1u);
  const std::vector<SeriesRow>& rows = s.pushes[0].rows;
  ASSERT_EQ(rows.size(), 501u);
  EXPECT_NEAR(rows.front().t, -1.0, 1e-12);
  EXPECT_NEAR(rows.back().t, 9.0, 1e-12);
  std::map<long, const SeriesRow*> at;  // by 50 t_rel
  for (const SeriesRow& r : rows) at[std::lround(r.t * 50)] = &r;
  // Zeroed by the push's baselines (th 2000, ff 1800, rf 1900, lf 1950).
  const SeriesRow& before = *at.at(-50);
  EXPECT_NEAR(*before.pdc[0], 0, 1e-9);
  EXPECT_NEAR(*before.pdc[1], 0, 1e-9);
  const SeriesRow& mid = *at.at(201);  // t_rel 4.02: rf on its plateau
  EXPECT_NEAR(*mid.pdc[0], -16.08, 1e-9);
  EXPECT_NEAR(*mid.pdc[1], 40.2, 1e-9);
  EXPECT_NEAR(*mid.pdc[2], 40, 1e-9);
  EXPECT_NEAR(*mid.pdc[3], 0, 1e-9);
  const SeriesRow& last = *at.at(450);  // t = 11: ff 10 x 9
  EXPECT_NEAR(*last.pdc[1], 90, 1e-9);
  // Yaw 2 deg/s from t0 against R_ref (= start), interpolated between the
  // 10 fps frames; pitch and roll 0.
  for (long k : {-50L, -1L, 0L, 1L, 25L, 199L, 225L, 226L, 450L}) {
    const SeriesRow& r = *at.at(k);
    ASSERT_TRUE(r.attitude_deg) << k;
    EXPECT_NEAR((*r.attitude_deg)[0], 2.0 * std::max(k / 50.0, 0.0), 1e-9) << k;
    EXPECT_NEAR((*r.attitude_deg)[1], 0, 1e-9) << k;
    EXPECT_NEAR((*r.attitude_deg)[2], 0, 1e-9) << k;
  }
  // Untracked 6.0 .. 6.5 s (t_rel 4 .. 4.5): a neighbour is over 0.1 s away
  // everywhere strictly between; the tracked ends themselves have values.
  EXPECT_TRUE(at.at(200)->attitude_deg);
  for (long k = 201; k <= 224; ++k) EXPECT_FALSE(at.at(k)->attitude_deg) << k;

  // signals.csv: raw PDC from t = 0 (both streams) to 12.5 (the video's end).
  ASSERT_EQ(s.signals.size(), 626u);
  EXPECT_NEAR(s.signals.front().t, 0.0, 1e-12);
  EXPECT_NEAR(s.signals.back().t, 12.5, 1e-12);
  const SeriesRow& raw = s.signals[250];  // t = 5: tau 3
  EXPECT_NEAR(raw.t, 5.0, 1e-12);
  EXPECT_NEAR(*raw.pdc[0], 2000 - 12, 1e-9);
  EXPECT_NEAR(*raw.pdc[1], 1830, 1e-9);
  EXPECT_NEAR(*raw.pdc[2], 1900 + 39.88, 1e-9);  // (39.6 + 39.8 + 3 x 40) / 5
  // Relative to R_0, the mean of the first second (at rest): yaw 6 deg.
  EXPECT_NEAR((*raw.attitude_deg)[0], 6.0, 1e-9);
  // After the log's end at 12 s no PDC; the video still has the attitude.
  EXPECT_FALSE(s.signals[601].pdc[1]);
  EXPECT_NEAR((*s.signals[601].attitude_deg)[0], 2.0 * (12.02 - kT0), 1e-9);

  const std::string series = series_table_csv(s);
  EXPECT_EQ(series.substr(0, series.find('\n')),
            "push_id,t_rel,th_pdc,ff_pdc,rf_pdc,lf_pdc,yaw_deg,pitch_deg,"
            "roll_deg");
  expect_row(series, {"0", "4.02"}, {"-16.08", "40.2", "40", "0", "", "", ""});
  const std::string signals = signals_table_csv(s);
  EXPECT_EQ(signals.substr(0, signals.find('\n')),
            "t,th_pdc,ff_pdc,rf_pdc,lf_pdc,yaw_deg,pitch_deg,roll_deg");
  expect_row(signals, {"6.2"}, {"1983.2", "1842", "1940", "1950", "", "", ""});
}

TEST(PushSeries, RotationAtInterpolatesAlongTheGeodesic) {
  Track track;
  const Eigen::Matrix3d a =
      Eigen::AngleAxisd(0.4, Eigen::Vector3d(0, 1, 1).normalized())
          .toRotationMatrix();
  const Eigen::Matrix3d b =
      a * Eigen::AngleAxisd(0.2, Eigen::Vector3d(1, 0, 0)).toRotationMatrix();
  for (int i = 0; i < 4; ++i) {
    TrackedFrame f;
    f.t = (20 + i) / 20.0;
    f.detected = i != 1;  // 1.00 tracked, 1.05 not, 1.10 and 1.15 tracked
    f.rotation = i == 0 ? a : b;
    track.frames.push_back(f);
  }
  // A quarter of the way from 1.00 to 1.10: a turned by 0.05 rad about x.
  const auto r = rotation_at(track, 1.025, 0.1);
  ASSERT_TRUE(r);
  const Eigen::Matrix3d expect =
      a * Eigen::AngleAxisd(0.05, Eigen::Vector3d(1, 0, 0)).toRotationMatrix();
  EXPECT_LT((*r - expect).norm(), 1e-12);
  EXPECT_LT((*rotation_at(track, 1.15, 0.1) - b).norm(), 1e-15);  // on a frame
  EXPECT_FALSE(rotation_at(track, 1.025, 0.07));  // 1.10 is 0.075 s away
  EXPECT_FALSE(rotation_at(track, 0.99, 0.1));    // nothing before
  EXPECT_FALSE(rotation_at(track, 1.16, 0.1));    // nothing after
}

}  // namespace
}  // namespace pushlab
