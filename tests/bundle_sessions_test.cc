// Tag bundles on generated sessions (pushlab synth --bundle): the fused pose
// against truth/poses.csv, as accurate as the single-tag session of the same
// seed, and kept with the bundle's first tag covered for a stretch.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>

#include "pushlab/io/csv_reader.h"
#include "pushlab/io/session.h"
#include "pushlab/track/tracker.h"
#include "test_support.h"

namespace pushlab {
namespace {

constexpr double kDeg = 180 / M_PI;
const std::string kArgs =
    "repeatability --pushes 2 --resolution 320x240 --seed 5 --occlusion 0 "
    "--no-distractor";

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * (v.size() - 1) + 0.5)];
}

struct TruthFrames {
  std::vector<Eigen::Matrix3d> rotation;
  std::vector<Eigen::Vector3d> position;
  std::vector<double> occluded;  // of the bundle's first tag
};

TruthFrames read_truth(const std::filesystem::path& dir) {
  TruthFrames truth;
  const CsvTable poses = read_csv((dir / "truth" / "poses.csv").string());
  const CsvTable frames = read_csv((dir / "truth" / "frames.csv").string());
  const int occluded = frames.require_column("occluded_frac");
  for (size_t i = 0; i < poses.rows.size(); ++i) {
    const Eigen::Vector3d v(poses.number(i, 1), poses.number(i, 2),
                            poses.number(i, 3));
    truth.rotation.push_back(
        v.norm() > 0
            ? Eigen::AngleAxisd(v.norm(), v.normalized()).toRotationMatrix()
            : Eigen::Matrix3d::Identity());
    truth.position.emplace_back(poses.number(i, 4), poses.number(i, 5),
                                poses.number(i, 6));
    truth.occluded.push_back(frames.number(i, occluded));
  }
  return truth;
}

struct Errors {
  std::vector<double> rotation_deg, translation_mm;
  long detected = 0;
};

// Errors of the frames [begin, end) of the track against truth.
Errors errors(const Track& track, const TruthFrames& truth, size_t begin = 0,
              size_t end = SIZE_MAX) {
  Errors e;
  for (size_t i = begin; i < std::min(end, track.frames.size()); ++i) {
    const TrackedFrame& f = track.frames[i];
    if (!f.detected) continue;
    ++e.detected;
    e.rotation_deg.push_back(
        Eigen::AngleAxisd(truth.rotation[i].transpose() * f.rotation).angle() *
        kDeg);
    e.translation_mm.push_back((f.position_m - truth.position[i]).norm() * 1e3);
  }
  return e;
}

Track track_session(const std::filesystem::path& dir, bool smooth) {
  TrackOptions options;
  options.smooth = smooth;
  return track_video(open_session(dir.string()), options);
}

void print(const char* what, const Errors& e) {
  std::printf(
      "%-22s detected %ld  rot p50 %.3f p95 %.3f deg  trans p50 %.2f "
      "p95 %.2f mm\n",
      what, e.detected, percentile(e.rotation_deg, 0.5),
      percentile(e.rotation_deg, 0.95), percentile(e.translation_mm, 0.5),
      percentile(e.translation_mm, 0.95));
}

// Two 40 mm tags beside where the single one is, each seen as well as it:
// their fused pose is at least as accurate, frame by frame and smoothed.
TEST(BundleSessions, FusedPoseIsAtLeastAsAccurateAsOneTag) {
  const auto single = test::generated_session("bundle-single", kArgs);
  const auto bundle =
      test::generated_session("bundle-two", kArgs + " --bundle 2");
  const TruthFrames truth = read_truth(single);
  for (bool smooth : {false, true}) {
    const Errors one = errors(track_session(single, smooth), truth);
    const Errors two =
        errors(track_session(bundle, smooth), read_truth(bundle));
    print(smooth ? "single tag, smoothed" : "single tag", one);
    print(smooth ? "bundle of 2, smoothed" : "bundle of 2", two);
    EXPECT_GE(two.detected, one.detected);
    EXPECT_LE(percentile(two.rotation_deg, 0.5),
              percentile(one.rotation_deg, 0.5));
    EXPECT_LE(percentile(two.rotation_deg, 0.95),
              percentile(one.rotation_deg, 0.95));
    EXPECT_LE(percentile(two.translation_mm, 0.95),
              percentile(one.translation_mm, 0.95));
  }
}

// The first of three tags under a finger from 4 to 9 s: every frame is
// still tracked, as accurately as the frames before.
TEST(BundleSessions, CoveredTagLosesNoFrame) {
  const auto dir = test::generated_session(
      "bundle-covered", kArgs + " --bundle 3 --bundle-cover 4,9");
  const TruthFrames truth = read_truth(dir);
  const Track track = track_session(dir, false);
  size_t begin = 0, end = 0;  // the frames with the first tag wholly covered
  for (size_t i = 0; i < truth.occluded.size(); ++i) {
    if (truth.occluded[i] < 0.99) continue;
    if (end == 0) begin = i;
    end = i + 1;
  }
  ASSERT_GT(end - begin, 140u);  // about 5 s at 30 fps
  for (size_t i = begin; i < end; ++i) {
    EXPECT_EQ(truth.occluded[i] >= 0.99, true) << i;  // one stretch
    EXPECT_TRUE(track.frames[i].detected) << i;
  }
  const Errors covered = errors(track, truth, begin, end);
  const Errors before = errors(track, truth, 0, begin);
  print("3 tags, before", before);
  print("3 tags, first covered", covered);
  EXPECT_EQ(covered.detected, static_cast<long>(end - begin));
  EXPECT_LT(percentile(covered.rotation_deg, 0.95),
            2 * percentile(before.rotation_deg, 0.95));
  EXPECT_LT(percentile(covered.translation_mm, 0.95),
            2 * percentile(before.translation_mm, 0.95));
}

// The window around the whole bundle finds what the full frame does.
TEST(BundleSessions, WindowSearchEqualsFullFrameDetection) {
  const auto dir = test::generated_session(
      "bundle-covered", kArgs + " --bundle 3 --bundle-cover 4,9");
  const Session session = open_session(dir.string());
  TrackOptions roi;
  roi.smooth = false;
  TrackOptions full = roi;
  full.use_roi = false;
  const Track a = track_video(session, roi);
  const Track b = track_video(session, full);
  ASSERT_EQ(a.frames.size(), b.frames.size());
  double worst = 0;
  int both = 0, only_one = 0;
  for (size_t i = 0; i < a.frames.size(); ++i) {
    if (a.frames[i].detected != b.frames[i].detected) ++only_one;
    if (!a.frames[i].detected || !b.frames[i].detected) continue;
    ++both;
    worst = std::max(worst, Eigen::AngleAxisd(a.frames[i].rotation.transpose() *
                                              b.frames[i].rotation)
                                    .angle() *
                                kDeg);
  }
  std::printf(
      "bundle ROI vs full frame: %d in both, %d in one only, largest "
      "rotation difference %.5f deg\n",
      both, only_one, worst);
  EXPECT_GT(both, 600);
  EXPECT_LE(only_one, 2);
  EXPECT_LE(worst, 0.05);
}

}  // namespace
}  // namespace pushlab
