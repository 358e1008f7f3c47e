// reject_excursions on hand-made tracks at 30 fps: the frames it must reject
// (a one-frame jump at the edge of a gap, a two-frame excursion inside a
// run) and those it must keep (an isolated detection after a long gap, two
// long runs split by a jump, a three-frame excursion).
#include "pushlab/track/excursions.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace pushlab {
namespace {

constexpr double kFps = 30;

// n frames; detected[i] false leaves frame i undetected; tilt_deg[i] turns
// frame i about x.
std::vector<TrackedFrame> make_track(const std::vector<int>& detected,
                                     const std::vector<double>& tilt_deg) {
  std::vector<TrackedFrame> frames(detected.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    frames[i].frame = static_cast<long>(i);
    frames[i].t = static_cast<double>(i) / kFps;
    frames[i].detected = detected[i] != 0;
    frames[i].rotation =
        Eigen::AngleAxisd(tilt_deg[i] * M_PI / 180, Eigen::Vector3d::UnitX())
            .toRotationMatrix();
    frames[i].position_m = Eigen::Vector3d(0, 0, 0.24);
  }
  return frames;
}

std::vector<int> detected_flags(const std::vector<TrackedFrame>& frames) {
  std::vector<int> flags;
  for (const TrackedFrame& f : frames) flags.push_back(f.detected ? 1 : 0);
  return flags;
}

// The track rejects nothing and keeps every detection.
void expect_all_kept(const std::vector<int>& det,
                     const std::vector<double>& tilt_deg) {
  std::vector<TrackedFrame> frames = make_track(det, tilt_deg);
  EXPECT_EQ(reject_excursions(frames, SmoothingOptions{}), 0);
  EXPECT_EQ(detected_flags(frames), det);
}

TEST(Excursions, OneFrameJumpBeforeTheTagIsLostIsRejected) {
  // Frames 0-9 at rest, frame 10 turned by 20 deg, 11-13 lost, 14-19 at
  // rest again (a finger covering the tag for 0.1 s).
  std::vector<int> det(20, 1);
  std::vector<double> tilt(20, 0.0);
  tilt[10] = 20;
  det[11] = det[12] = det[13] = 0;
  std::vector<TrackedFrame> frames = make_track(det, tilt);
  EXPECT_EQ(reject_excursions(frames, SmoothingOptions{}), 1);
  std::vector<int> want = det;
  want[10] = 0;
  EXPECT_EQ(detected_flags(frames), want);
  // The rejected frame keeps its place and time, and no pose.
  EXPECT_EQ(frames[10].frame, 10);
  EXPECT_DOUBLE_EQ(frames[10].t, 10 / kFps);
  EXPECT_TRUE(frames[10].rotation.isIdentity());
}

TEST(Excursions, TwoFrameExcursionInsideARunIsRejected) {
  std::vector<int> det(20, 1);
  std::vector<double> tilt(20, 0.0);
  tilt[8] = tilt[9] = 12;
  std::vector<TrackedFrame> frames = make_track(det, tilt);
  EXPECT_EQ(reject_excursions(frames, SmoothingOptions{}), 2);
  EXPECT_FALSE(frames[8].detected);
  EXPECT_FALSE(frames[9].detected);
  EXPECT_TRUE(frames[7].detected);
  EXPECT_TRUE(frames[10].detected);
}

TEST(Excursions, IsolatedDetectionAfterALongGapIsKept) {
  // 0.5 s without the tag (more than max_gap_s = 0.25 s): nothing to
  // compare frame 25 with, whatever its pose.
  std::vector<int> det(40, 0);
  std::vector<double> tilt(40, 0.0);
  for (int i = 0; i < 10; ++i) det[i] = 1;
  det[25] = 1;
  tilt[25] = 20;
  expect_all_kept(det, tilt);
}

TEST(Excursions, LongRunsSplitByAJumpAreKept) {
  // A real change of pose seen as a jump between two runs of 10 frames.
  std::vector<int> det(20, 1);
  std::vector<double> tilt(20, 0.0);
  for (int i = 10; i < 20; ++i) tilt[i] = 8;
  expect_all_kept(det, tilt);
}

TEST(Excursions, ThreeFrameExcursionIsKeptAtTheDefault) {
  std::vector<int> det(20, 1);
  std::vector<double> tilt(20, 0.0);
  tilt[8] = tilt[9] = tilt[10] = 12;
  std::vector<TrackedFrame> frames = make_track(det, tilt);
  EXPECT_EQ(reject_excursions(frames, SmoothingOptions{}), 0);
  // ... and rejected when three frames are allowed to be an excursion.
  EXPECT_EQ(reject_excursions(frames, SmoothingOptions{}, 3), 3);
}

}  // namespace
}  // namespace pushlab
