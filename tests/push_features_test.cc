// lib/features: the visual features of docs/methods.md section 1 on hand-made
// tracks (closed forms), then every feature of generated sessions against
// the generator's independent truth/pushes.csv.
#include "pushlab/features/push_features.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "pushlab/features/rotation.h"
#include "pushlab/io/csv_reader.h"
#include "pushlab/io/push_table.h"
#include "pushlab/io/session.h"
#include "test_support.h"
#include "truth_track.h"

namespace pushlab {
namespace {

constexpr double kDeg = 180.0 / M_PI;

Eigen::Matrix3d rot(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

TEST(Rotation, ChordalMeanOfSymmetricRotationsIsTheirCentre) {
  const Eigen::Matrix3d c = rot({1, 2, 3}, 0.4);
  const std::vector<Eigen::Matrix3d> rs{
      c * rot({0, 0, 1}, 0.1), c * rot({0, 0, 1}, -0.1),
      c * rot({1, 0, 0}, 0.05), c * rot({1, 0, 0}, -0.05)};
  EXPECT_LT((chordal_mean_rotation(rs) - c).norm(), 1e-12);
  // Two rotations about one axis: the mean is the half-way rotation.
  const Eigen::Matrix3d m =
      chordal_mean_rotation({rot({0, 1, 0}, 0.2), rot({0, 1, 0}, 0.6)});
  EXPECT_LT((m - rot({0, 1, 0}, 0.4)).norm(), 1e-12);
}

TEST(Rotation, TaitBryanZyxClosedForm) {
  const Eigen::Matrix3d r =
      rot({0, 0, 1}, 0.3) * rot({0, 1, 0}, 0.2) * rot({1, 0, 0}, -0.1);
  const Eigen::Vector3d a = tait_bryan_zyx_angles(r);
  EXPECT_NEAR(a[0], 0.3, 1e-12);
  EXPECT_NEAR(a[1], 0.2, 1e-12);
  EXPECT_NEAR(a[2], -0.1, 1e-12);
  const Eigen::Vector3d v = rotation_vector(rot({0, 0, 1}, -0.25));
  EXPECT_NEAR(v.z(), -0.25, 1e-15);
  EXPECT_LT((rotation_matrix(v) - rot({0, 0, 1}, -0.25)).norm(), 1e-15);
}

// 10 fps from -1 s: the object starts at `start` (in camera), then turns by
// angle(t) about `axis` (object frame) and shifts by shift(t) (m).
Track make_track(const Eigen::Matrix3d& start, const Eigen::Vector3d& axis,
                 double (*angle)(double), double (*shift)(double),
                 double t_end = 9.0) {
  Track track;
  for (long frame = 0; - 1.0 + 0.1 * frame <= t_end + 1e-9; ++frame) {
    const double t = -1.0 + 0.1 * frame;
    TrackedFrame f;
    f.frame = frame;
    f.t = t;
    f.detected = true;
    f.rotation = start * rot(axis, angle(t));
    f.position_m =
        Eigen::Vector3d(0.01, 0.0, 0.25) + Eigen::Vector3d(shift(t), 0, 0);
    track.frames.push_back(f);
  }
  return track;
}

// A bump 0 -> 0.1 rad -> 0 over [0, 6] s, peak at 3 s; at rest after.
double bump(double t) {
  return t <= 0 || t >= 6 ? 0.0 : 0.1 * std::sin(M_PI * t / 6.0);
}
double shift2mm(double t) {
  return t <= 0 || t >= 6 ? 0.0 : 0.002 * std::sin(M_PI * t / 6.0);
}

TEST(VisualFeatures, RotationVectorDeltaAndAnglesAtThePeak) {
  const Eigen::Matrix3d start = rot({0.2, 1, 0.1}, 2.5);
  const Track track = make_track(start, {0, 0, 1}, bump, shift2mm);
  const SessionManifest::Timing timing;  // window [0, 7]
  const VisualFeatures v =
      compute_visual_features(track, 0.0, timing, {0, 0, -1});
  ASSERT_TRUE(v.visual_ok);
  ASSERT_TRUE(v.rotation_vector);
  EXPECT_NEAR(*v.t_star, 3.0, 1e-9);
  EXPECT_NEAR(v.rotation_vector->x(), 0.0, 1e-12);
  EXPECT_NEAR(v.rotation_vector->y(), 0.0, 1e-12);
  EXPECT_NEAR(v.rotation_vector->z(), 0.1, 1e-12);
  EXPECT_NEAR(*v.rot_deg, 0.1 * kDeg, 1e-10);
  EXPECT_NEAR(*v.delta_deg, -0.1 * kDeg, 1e-10);  // V_r . (0, 0, -1)
  EXPECT_NEAR(*v.yaw_deg, 0.1 * kDeg, 1e-10);
  EXPECT_NEAR(*v.pitch_deg, 0.0, 1e-10);
  EXPECT_NEAR(*v.roll_deg, 0.0, 1e-10);
  EXPECT_NEAR(*v.trans_mm, 2.0, 1e-9);
  EXPECT_NEAR(*v.tracked_frac, 1.0, 1e-12);
  ASSERT_TRUE(v.return_deg);
  EXPECT_NEAR(*v.return_deg, 0.0, 1e-9);  // back at rest 1 s after
}

// Unsmoothed frames (independent errors) of sd (a, a, b) rad and s m: V_r
// about z of angle theta moves by J_r^-1 (e* - R_V^T e_ref), so vr_z_sd =
// b sqrt(1 + 1/N) and, J_r^-1 J_r^-T being ((theta/2) / sin(theta/2))^2 on
// the x-y plane, vr_x_sd = a sqrt(1 + 1/N) (theta/2) / sin(theta/2).
TEST(VisualFeatures, FeatureSdFromTheFramesSd) {
  const double a = 2e-3, b = 1e-4, s = 3e-5;
  Track track = make_track(rot({0.2, 1, 0.1}, 2.5), {0, 0, 1}, bump, shift2mm);
  for (TrackedFrame& f : track.frames) {
    f.rotation_sd_rad = {a, a, b};
    f.position_sd_m = Eigen::Vector3d::Constant(s);
  }
  const SessionManifest::Timing timing;
  const VisualFeatures v =
      compute_visual_features(track, 0.0, timing, {0, 0, -1});
  ASSERT_TRUE(v.rotation_vector_sd && v.delta_sd_deg && v.rot_sd_deg &&
              v.trans_sd_mm);
  const double n = static_cast<double>(
      reference_pose(track, 0.0, timing, 0.5)->frames.size());
  ASSERT_EQ(n, 6);  // -0.5, -0.4, ..., 0
  const double k = std::sqrt(1 + 1 / n), half = 0.05;
  EXPECT_NEAR((*v.rotation_vector_sd)[2], b * k, 1e-15);
  EXPECT_NEAR((*v.rotation_vector_sd)[0], a * k * half / std::sin(half), 1e-12);
  EXPECT_NEAR((*v.rotation_vector_sd)[1], a * k * half / std::sin(half), 1e-12);
  EXPECT_NEAR(*v.delta_sd_deg, b * k * kDeg, 1e-12);
  EXPECT_NEAR(*v.rot_sd_deg, b * k * kDeg, 1e-12);
  // The displacement is along camera x: its sd, in mm.
  EXPECT_NEAR(*v.trans_sd_mm, s * k * 1000, 1e-12);

  // track.csv: the frames' sd; a position sd of zero is not known.
  track.frames[0].position_sd_m = Eigen::Vector3d::Zero();
  const CsvTable csv = parse_csv(track_table_csv(track), "track.csv");
  EXPECT_NEAR(csv.number(1, csv.require_column("rx_sd")), a, 1e-15);
  EXPECT_NEAR(csv.number(1, csv.require_column("rz_sd")), b, 1e-15);
  EXPECT_NEAR(csv.number(1, csv.require_column("ty_sd")), s, 1e-15);
  EXPECT_FALSE(csv.optional_number(0, csv.require_column("tx_sd")));
  // Without a position sd the displacement has none either.
  for (TrackedFrame& f : track.frames) f.position_sd_m.setZero();
  EXPECT_FALSE(
      compute_visual_features(track, 0.0, timing, {0, 0, -1}).trans_sd_mm);
}

TEST(VisualFeatures, ReferenceIsTheMeanOfTheFramesBeforeT0) {
  // Before t0 the frames alternate +-0.02 rad about x around `start`: the
  // reference is `start`, so V_r at the peak is still exactly 0.1 about z.
  const Eigen::Matrix3d start = rot({1, 0, 0}, 3.0);
  Track track = make_track(start, {0, 0, 1}, bump, shift2mm);
  int k = 0;
  for (TrackedFrame& f : track.frames) {
    if (f.t <= 0 && f.t >= -0.5) {
      f.rotation = start * rot({1, 0, 0}, (k++ % 2 ? 0.02 : -0.02));
    }
  }
  ASSERT_EQ(k % 2, 0);
  const VisualFeatures v = compute_visual_features(
      track, 0.0, SessionManifest::Timing{}, {0, 0, -1});
  ASSERT_TRUE(v.visual_ok);
  EXPECT_LT((v.r_ref - start).norm(), 1e-12);
  EXPECT_NEAR(v.rotation_vector->z(), 0.1, 1e-12);
  // Without frames before t0 the first tracked frame of the window is used.
  Track late = make_track(start, {0, 0, 1}, bump, shift2mm);
  for (TrackedFrame& f : late.frames) f.detected = f.t > 0.05;
  const VisualFeatures w =
      compute_visual_features(late, 0.0, SessionManifest::Timing{}, {0, 0, -1});
  ASSERT_TRUE(w.visual_ok);
  EXPECT_NEAR(w.rotation_vector->z(), 0.1 - bump(0.1), 1e-12);
}

TEST(VisualFeatures, PrecisionWeightingKeepsNoisyTiltFromPickingTheInstant) {
  // A 0.05 rad tilt spike about x at 1 s, and the yaw bump (peak 0.1 rad at
  // 3 s) scaled to 0.03 rad: |v| is largest at the spike, but with the tilt
  // 100 x less precise than yaw the weighted maximum is the yaw peak.
  const Eigen::Matrix3d start = Eigen::Matrix3d::Identity();
  Track track = make_track(start, {0, 0, 1}, bump, shift2mm);
  for (TrackedFrame& f : track.frames) {
    f.rotation = rot({0, 0, 1}, 0.3 * bump(f.t));
    if (std::fabs(f.t - 1.0) < 1e-6) f.rotation = rot({1, 0, 0}, 0.05);
  }
  const SessionManifest::Timing timing;
  const VisualFeatures equal =
      compute_visual_features(track, 0.0, timing, {0, 0, -1});
  EXPECT_NEAR(*equal.t_star, 1.0, 1e-9);  // equal sd: argmax |v|
  EXPECT_NEAR(equal.rotation_vector->x(), 0.05, 1e-12);
  for (TrackedFrame& f : track.frames) f.rotation_sd_rad = {1e-2, 1e-2, 1e-4};
  const VisualFeatures weighted =
      compute_visual_features(track, 0.0, timing, {0, 0, -1});
  EXPECT_NEAR(*weighted.t_star, 3.0, 1e-9);
  EXPECT_NEAR(weighted.rotation_vector->z(), 0.03, 1e-12);
}

TEST(VisualFeatures, TrackedFractionBelowHalfMakesVisualMissing) {
  Track track =
      make_track(Eigen::Matrix3d::Identity(), {0, 0, 1}, bump, shift2mm);
  // Window [0, 7] holds 71 frames; lose all but 35 of them.
  int in_window = 0, kept = 0;
  for (TrackedFrame& f : track.frames) {
    if (f.t < 0 || f.t > 7) continue;
    ++in_window;
    f.detected = kept < 35 && (in_window % 2 == 0);
    kept += f.detected;
  }
  ASSERT_EQ(in_window, 71);
  const VisualFeatures v = compute_visual_features(
      track, 0.0, SessionManifest::Timing{}, {0, 0, -1});
  ASSERT_TRUE(v.tracked_frac);
  EXPECT_NEAR(*v.tracked_frac, 35.0 / 71.0, 1e-12);
  EXPECT_FALSE(v.visual_ok);
  EXPECT_FALSE(v.rotation_vector);
  EXPECT_FALSE(v.trans_mm);
  // One frame more and it is back (36 / 71 > 0.5).
  for (TrackedFrame& f : track.frames) {
    if (f.t > 0.05 && f.t < 7 && !f.detected) {
      f.detected = true;
      break;
    }
  }
  const VisualFeatures w = compute_visual_features(
      track, 0.0, SessionManifest::Timing{}, {0, 0, -1});
  EXPECT_NEAR(*w.tracked_frac, 36.0 / 71.0, 1e-12);
  EXPECT_TRUE(w.visual_ok);
}

TEST(VisualFeatures, WindowPastTheEndOfTheVideoIsMissing) {
  // The video ends at 4 s, inside the window [0, 7].
  const Track track =
      make_track(Eigen::Matrix3d::Identity(), {0, 0, 1}, bump, shift2mm, 4.0);
  const VisualFeatures v = compute_visual_features(
      track, 0.0, SessionManifest::Timing{}, {0, 0, -1});
  EXPECT_FALSE(v.visual_ok);
  ASSERT_TRUE(v.tracked_frac);
  EXPECT_NEAR(*v.tracked_frac, 41.0 / 71.0, 0.02);  // 3 s of 7 lost
}

// Session-level: slip from pk4 and from a pose that does not come back.
SessionFeatures slip_session(double (*angle)(double),
                             std::optional<double> slip_pk4) {
  SessionManifest m;
  m.name = "slip";
  m.push_finger = "ff";
  BiotacLog log;
  log.file = "biotac.csv";
  // Three pushes at 0, 10, 20 s; residual pk4 = 1, 1, 5 counts.
  for (int i = 0; i <= 3000; ++i) {
    const double t = -1.0 + i * 0.01;
    log.t.push_back(t);
    const double local = std::fmod(t + 10.0, 10.0);
    const double residual = t >= 19.5 ? 5.0 : 1.0;
    log.pdc["ff"].push_back(local > 0 && local < 9 ? residual : 0.0);
  }
  PushLog pushes;
  for (int k = 0; k < 3; ++k) {
    PushCommand p;
    p.push_id = k;
    p.t_start = 10.0 * k;
    pushes.pushes.push_back(p);
  }
  Track track;
  for (int i = 0; i <= 290; ++i) {
    TrackedFrame f;
    f.frame = i;
    f.t = -1.0 + i * 0.1;
    f.detected = true;
    f.rotation = rot({0, 0, 1}, f.t >= 10 && f.t < 20 ? angle(f.t - 10) : 0);
    track.frames.push_back(f);
  }
  FeatureOptions o;
  o.slip_pk4 = slip_pk4;
  return compute_session_features(m, log, pushes, track, o);
}

double stays(double t) { return t <= 0 ? 0.0 : std::min(t, 3.0) * 0.01; }

TEST(SessionFeatures, SlipFromResidualPdcAndFromAPoseThatStays) {
  // Median |pk4| = 1 -> threshold 3: push 2 (pk4 = 5 - 0... ) slips.
  const SessionFeatures s = slip_session(bump, std::nullopt);
  ASSERT_EQ(s.pushes.size(), 3u);
  EXPECT_NEAR(*s.slip_pk4, 3.0, 1e-9);
  EXPECT_NEAR(*s.pushes[0].haptic.pk4, 1.0, 1e-9);
  EXPECT_NEAR(*s.pushes[2].haptic.pk4, 5.0, 1e-9);
  EXPECT_EQ(s.pushes[0].slip, std::optional<bool>(false));
  EXPECT_EQ(s.pushes[1].slip, std::optional<bool>(false));  // bump returns
  EXPECT_EQ(s.pushes[2].slip, std::optional<bool>(true));
  // Push 1 ends 0.03 rad = 1.72 deg off its reference: a slip.
  const SessionFeatures t = slip_session(stays, std::nullopt);
  EXPECT_NEAR(*t.pushes[1].visual.return_deg, 0.03 * kDeg, 1e-9);
  EXPECT_EQ(t.pushes[1].slip, std::optional<bool>(true));
  // An explicit threshold replaces the median rule.
  const SessionFeatures u = slip_session(bump, 10.0);
  EXPECT_EQ(u.pushes[2].slip, std::optional<bool>(false));
}

// --- generated sessions ---------------------------------------------------

struct Truth {
  CsvTable table;
  double value(size_t row, const char* column) const {
    return table.number(row, table.require_column(column));
  }
};

SessionFeatures features_of(const std::filesystem::path& dir) {
  SessionOpenOptions open;
  open.scan_video = false;
  const Session session = open_session(dir.string(), open);
  return compute_session_features(session, test::track_from_truth(dir));
}

void expect_matches_truth(const std::string& name, const std::string& args) {
  const auto dir = test::generated_session(name, args);
  const SessionFeatures s = features_of(dir);
  const Truth truth{read_csv((dir / "truth" / "pushes.csv").string())};
  ASSERT_EQ(s.pushes.size(), truth.table.rows.size());
  ASSERT_GT(s.pushes.size(), 3u);
  for (size_t i = 0; i < s.pushes.size(); ++i) {
    const PushFeatures& f = s.pushes[i];
    ASSERT_TRUE(f.haptic.haptic_ok) << i;
    ASSERT_TRUE(f.visual.visual_ok) << i;
    EXPECT_NEAR(*f.haptic.pk1, truth.value(i, "pk1"), 1e-4) << i;
    EXPECT_NEAR(*f.haptic.pk2, truth.value(i, "pk2"), 1e-4) << i;
    EXPECT_NEAR(*f.haptic.pk3, truth.value(i, "pk3"), 1e-4) << i;
    EXPECT_NEAR(*f.haptic.pk4, truth.value(i, "pk4"), 1e-4) << i;
    const Eigen::Vector3d& vr = *f.visual.rotation_vector;
    EXPECT_NEAR(vr.x(), truth.value(i, "vr_x"), 1e-7) << i;
    EXPECT_NEAR(vr.y(), truth.value(i, "vr_y"), 1e-7) << i;
    EXPECT_NEAR(vr.z(), truth.value(i, "vr_z"), 1e-7) << i;
    EXPECT_NEAR(*f.visual.delta_deg, truth.value(i, "delta_deg"), 1e-5) << i;
    EXPECT_NEAR(*f.visual.rot_deg, truth.value(i, "rot_deg"), 1e-5) << i;
    EXPECT_NEAR(*f.visual.yaw_deg, truth.value(i, "yaw_deg"), 1e-5) << i;
    EXPECT_NEAR(*f.visual.pitch_deg, truth.value(i, "pitch_deg"), 1e-5) << i;
    EXPECT_NEAR(*f.visual.roll_deg, truth.value(i, "roll_deg"), 1e-5) << i;
    EXPECT_NEAR(*f.visual.trans_mm, truth.value(i, "trans_mm"), 1e-5) << i;
    EXPECT_DOUBLE_EQ(*f.visual.tracked_frac, 1.0) << i;
  }
}

TEST(SessionFeatures, NoiseFreeYawSessionEqualsTruth) {
  expect_matches_truth(
      "feat-yaw",
      "hybrid-direction --noise 0 --occlusion 0 --duration-scale 0.25 "
      "--pushes 9 --fps 15 --seed 21 --resolution 320x240");
}

TEST(SessionFeatures, NoiseFreePitchSessionWithClockOffsetEqualsTruth) {
  expect_matches_truth(
      "feat-pitch",
      "multi-direction --manipulation pitch --noise 0 --occlusion 0 "
      "--duration-scale 0.3 --pushes 8 --fps 15 --seed 22 "
      "--resolution 320x240 --clock-offset 12.5");
}

double p95(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const double pos = 0.95 * (v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  return i + 1 < v.size() ? v[i] + (pos - i) * (v[i + 1] - v[i]) : v[i];
}

TEST(SessionFeatures, NoisyPdcKeepsPkWithinTheTargets) {
  const auto dir = test::generated_session(
      "feat-noisy",
      "multi-distance --noise 1 --occlusion 0 --duration-scale 1 --fps 5 "
      "--seed 31 --resolution 320x240");
  const SessionFeatures s = features_of(dir);
  const Truth truth{read_csv((dir / "truth" / "pushes.csv").string())};
  std::vector<double> excess[3], pk4_err;
  for (size_t i = 0; i < s.pushes.size(); ++i) {
    const HapticFeatures& h = s.pushes[i].haptic;
    ASSERT_TRUE(h.haptic_ok) << i;
    const double got[3] = {*h.pk1, *h.pk2, *h.pk3};
    const char* names[3] = {"pk1", "pk2", "pk3"};
    for (int k = 0; k < 3; ++k) {
      const double want = truth.value(i, names[k]);
      excess[k].push_back(std::fabs(got[k] - want) - 0.02 * std::fabs(want));
    }
    pk4_err.push_back(std::fabs(*h.pk4 - truth.value(i, "pk4")));
  }
  for (int k = 0; k < 3; ++k) EXPECT_LE(p95(excess[k]), 0.5) << "pk" << k + 1;
  EXPECT_LE(p95(pk4_err), 2.0);
  // The noise is real: the features are not simply the truth.
  EXPECT_GT(*std::max_element(pk4_err.begin(), pk4_err.end()), 1e-3);
}

TEST(SessionFeatures, PushPartlyOutsideTheRecordingIsFlaggedOthersAreNot) {
  const auto src = test::generated_session(
      "feat-yaw",
      "hybrid-direction --noise 0 --occlusion 0 --duration-scale 0.25 "
      "--pushes 9 --fps 15 --seed 21 --resolution 320x240");
  const auto dir = test::fresh_dir("feat-outside");
  std::filesystem::copy(src, dir, std::filesystem::copy_options::recursive);
  const SessionFeatures before = features_of(dir);
  // One more push whose window [t, t + 1.75] runs past the end.
  const Track track = test::track_from_truth(dir);
  const double t_end = track.frames.back().t;
  std::string log = test::read_text(dir / "pushes.csv");
  log += "99," + std::to_string(t_end - 0.5) + ",0,0,8,0,0,,1\n";
  test::write_text(dir / "pushes.csv", log);
  const SessionFeatures after = features_of(dir);
  ASSERT_EQ(after.pushes.size(), before.pushes.size() + 1);
  const PushFeatures& last = after.pushes.back();
  EXPECT_EQ(last.push.push_id, 99);
  EXPECT_FALSE(last.haptic.haptic_ok);
  EXPECT_FALSE(last.haptic.pk4);
  EXPECT_FALSE(last.visual.visual_ok);
  EXPECT_FALSE(last.visual.rotation_vector);
  for (size_t i = 0; i < before.pushes.size(); ++i) {
    EXPECT_TRUE(after.pushes[i].haptic.haptic_ok);
    EXPECT_TRUE(after.pushes[i].visual.visual_ok);
    EXPECT_EQ(*after.pushes[i].haptic.pk1, *before.pushes[i].haptic.pk1);
    EXPECT_EQ(*after.pushes[i].visual.delta_deg,
              *before.pushes[i].visual.delta_deg);
  }
  // And in pushes.csv its feature fields are empty, its flags 0.
  const CsvTable csv = parse_csv(push_table_csv(after), "pushes.csv");
  const size_t row = csv.rows.size() - 1;
  EXPECT_EQ(csv.rows[row][csv.require_column("pk1")], "");
  EXPECT_EQ(csv.rows[row][csv.require_column("vr_z")], "");
  EXPECT_EQ(csv.rows[row][csv.require_column("haptic_ok")], "0");
  EXPECT_EQ(csv.rows[row][csv.require_column("visual_ok")], "0");
  EXPECT_EQ(csv.rows[0][csv.require_column("visual_ok")], "1");
  // Its reason names both: the window runs past the log and the video.
  EXPECT_EQ(csv.rows[row][csv.require_column("reason")],
            "haptic: window past the BioTac log; visual: window past the "
            "recording");
  EXPECT_EQ(csv.rows[0][csv.require_column("reason")], "");
  // The spring finger's peak is missing too.
  EXPECT_EQ(csv.rows[row][csv.require_column("spring_pdc")], "");
  EXPECT_NE(csv.rows[0][csv.require_column("spring_pdc")], "");
  // spring_pdc (the session has a spring finger) follows the standard
  // columns, then reason, then the carried ones in push-log order.
  EXPECT_EQ(csv.header.back(), "spring_disp_mm");
  EXPECT_EQ(csv.header[push_table_columns().size()], "spring_pdc");
  EXPECT_EQ(csv.header[push_table_columns().size() + 1], "reason");
  EXPECT_EQ(csv.header[push_table_columns().size() + 2], "repeat");
}

}  // namespace
}  // namespace pushlab
