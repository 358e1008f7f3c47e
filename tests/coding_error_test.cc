// The error inter-frame video coding adds to the poses (coding_error.h), on
// tracks built here: a smooth error known in closed form on the inter-coded
// frames, none on the intra frames, white measurement noise of known sd.
#include "pushlab/track/coding_error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pushlab/track/so3.h"

namespace pushlab {
namespace {

constexpr double kFps = 30;
constexpr double kNoise = 2e-5;  // rad, per axis, white

// A turn about z, 2 deg at 0.3 Hz, with every gop-th frame intra; the
// inter-coded frames carry coding(t) about z (rad) and the noise.
std::vector<TrackedFrame> make_track(int frames, int gop, double coding_rms,
                                     unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0, kNoise);
  std::vector<TrackedFrame> out;
  for (int i = 0; i < frames; ++i) {
    TrackedFrame f;
    f.frame = i;
    f.t = i / kFps;
    f.detected = true;
    f.inter_coded = i % gop != 0;
    const double turn = 0.035 * std::sin(2 * M_PI * 0.3 * f.t);
    // Smooth and of rms coding_rms over the phases the intra frames see
    // (0.37 Hz against a gop of 1/3 s: no aliasing onto the intra frames).
    double error =
        std::sqrt(2.0) * coding_rms * std::sin(2 * M_PI * 0.37 * f.t);
    if (!f.inter_coded) error = 0;
    const Eigen::Vector3d noise(normal(rng), normal(rng), normal(rng));
    f.rotation = exp_rotation(Eigen::Vector3d(0, 0, turn + error) + noise);
    f.position_m = Eigen::Vector3d(0.01, 0, 0.3);
    f.rotation_sd_rad = Eigen::Vector3d::Constant(kNoise);
    f.position_sd_m = Eigen::Vector3d::Constant(1e-5);
    out.push_back(f);
  }
  return out;
}

TEST(CodingError, MeasuresTheInterFramesSmoothErrorAtTheIntraFrames) {
  const double rms = 3e-4;  // 0.017 deg, 15 x the noise
  const std::vector<TrackedFrame> track = make_track(30000, 10, rms, 1);
  const CodingError c = estimate_coding_error(track, track);
  EXPECT_EQ(c.inter_frames, 27000);
  EXPECT_GT(c.intra_frames, 2900);
  // About z the coding's rms (the sample of sin^2 over 3000 phases is
  // within 5 %); about x and y, where there is only noise, ~0.
  EXPECT_NEAR(c.sd[2], rms, 0.05 * rms);
  // The noise's part of the jumps is taken out: without it these would be
  // 1.2 x the noise.
  EXPECT_LT(c.sd[0], 0.3 * kNoise);
  EXPECT_LT(c.sd[1], 0.3 * kNoise);
  EXPECT_EQ(c.sd[3], 0);  // positions do not move and carry no error
}

TEST(CodingError, IntraOnlyVideoAddsNothing) {
  std::vector<TrackedFrame> track = make_track(600, 1, 0, 2);
  const CodingError c = estimate_coding_error(track, track);
  EXPECT_EQ(c.inter_frames, 0);
  EXPECT_TRUE(c.sd.isZero());
  const Eigen::Vector3d before = track[300].rotation_sd_rad;
  add_coding_error(track, c);
  EXPECT_EQ(track[300].rotation_sd_rad, before);
}

TEST(CodingError, TooFewIntraFramesIsNotKnown) {
  // One intra frame per 300: two usable in 600 frames, fewer than 5.
  const std::vector<TrackedFrame> track = make_track(600, 300, 3e-4, 3);
  const CodingError c = estimate_coding_error(track, track);
  EXPECT_EQ(c.intra_frames, 1);  // frame 0 has no left neighbours
  EXPECT_FALSE(c.sd.allFinite());
}

TEST(CodingError, OnlyFramesThatMovedSinceTheIntraFrameGetIt) {
  // Still until frame 40, then a 1 deg step; intra frames at 0 and 60.
  std::vector<TrackedFrame> track;
  for (int i = 0; i < 100; ++i) {
    TrackedFrame f;
    f.frame = i;
    f.detected = true;
    f.inter_coded = i % 60 != 0;
    f.rotation = exp_rotation(Eigen::Vector3d(0, 0, i >= 40 ? 0.01745 : 0));
    f.rotation_sd_rad = Eigen::Vector3d::Constant(1e-4);
    f.position_sd_m = Eigen::Vector3d::Constant(1e-5);
    track.push_back(f);
  }
  const std::vector<bool> moved = moved_since_intra(track);
  EXPECT_FALSE(moved[0]);
  EXPECT_FALSE(moved[39]);
  EXPECT_TRUE(moved[40]);
  EXPECT_TRUE(moved[59]);
  EXPECT_FALSE(moved[60]);  // the step is before this intra frame
  EXPECT_FALSE(moved[99]);
  CodingError c;
  c.sd << 3e-4, 0, 4e-4, 0, 0, 2e-5;
  add_coding_error(track, c);
  EXPECT_DOUBLE_EQ(track[39].rotation_sd_rad[2], 1e-4);
  EXPECT_NEAR(track[45].rotation_sd_rad[2], std::hypot(1e-4, 4e-4), 1e-12);
  EXPECT_NEAR(track[45].rotation_sd_rad[0], std::hypot(1e-4, 3e-4), 1e-12);
  EXPECT_DOUBLE_EQ(track[45].rotation_sd_rad[1], 1e-4);
  EXPECT_NEAR(track[45].position_sd_m[2], std::hypot(1e-5, 2e-5), 1e-12);
  EXPECT_DOUBLE_EQ(track[70].rotation_sd_rad[2], 1e-4);
}

TEST(CodingError, AnUndetectedIntraFrameLeavesItsGroupUnknown) {
  std::vector<TrackedFrame> track = make_track(40, 20, 0, 4);
  track[20].detected = false;
  const std::vector<bool> moved = moved_since_intra(track);
  EXPECT_TRUE(moved[25]);  // no anchor: not known, so counted as moved
  EXPECT_FALSE(moved[0]);
}

}  // namespace
}  // namespace pushlab
