// lib/track/pixel_budget: which frames the smoothing will not average, from
// corners moved by hand-computed amounts (a 100 px square at 1 m seen with
// a 1000 px focal length: 1 px across the view is 1 mm, and 1 % of its size
// is 10 mm along it).
#include "pushlab/track/pixel_budget.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pushlab {
namespace {

using Corners = std::array<cv::Point2d, 4>;

// A square of side `side` px centred at (cx, cy), turned by `turn_deg`.
Corners square(double cx, double cy, double side, double turn_deg = 0) {
  const double a = turn_deg * M_PI / 180, h = side / 2;
  const double c = std::cos(a), s = std::sin(a);
  Corners out;
  const double xs[4] = {-h, h, h, -h}, ys[4] = {h, h, -h, -h};
  for (int k = 0; k < 4; ++k) {
    out[k] = {cx + c * xs[k] - s * ys[k], cy + s * xs[k] + c * ys[k]};
  }
  return out;
}

constexpr double kDepth = 1.0, kFocal = 1000, kDt = 1.0 / 30;

// At 30 fps the defaults allow 2 mm + 30 mm/s x dt = 3 mm, 2 + 1 = 3 deg.
TEST(PixelBudget, MotionAgainstTheSmoothingsJumpLimits) {
  const SmoothingOptions o;
  const Corners before = square(300, 200, 100);
  EXPECT_FALSE(outpaces_smoothing(before, square(302.9, 200, 100), kDt, kDepth,
                                  kFocal, o));
  EXPECT_TRUE(outpaces_smoothing(before, square(303.1, 200, 100), kDt, kDepth,
                                 kFocal, o));
  // 2 px across and 2.5 mm along (side 100 -> 100.25 px): 3.2 mm together.
  EXPECT_TRUE(outpaces_smoothing(before, square(302, 200, 100.25), kDt, kDepth,
                                 kFocal, o));
  EXPECT_FALSE(outpaces_smoothing(before, square(300, 200, 100.29), kDt, kDepth,
                                  kFocal, o));
  EXPECT_TRUE(outpaces_smoothing(before, square(300, 200, 100.31), kDt, kDepth,
                                 kFocal, o));
  EXPECT_FALSE(outpaces_smoothing(before, square(300, 200, 100, 2.9), kDt,
                                  kDepth, kFocal, o));
  EXPECT_TRUE(outpaces_smoothing(before, square(300, 200, 100, -3.1), kDt,
                                 kDepth, kFocal, o));
  // Twice as far, a pixel is 2 mm: 1.6 px is 3.2 mm.
  EXPECT_TRUE(
      outpaces_smoothing(before, square(301.6, 200, 100), kDt, 2.0, kFocal, o));
  // At 10 fps the limit is 2 + 3 = 5 mm.
  EXPECT_FALSE(outpaces_smoothing(before, square(304.9, 200, 100), 0.1, kDepth,
                                  kFocal, o));
}

// 0.15 s each side at 30 fps is 4.5 frames: a frame is averaged over a half
// window once 5 frames before it were followed in one segment.
TEST(PixelBudget, FullBudgetUntilAHalfWindowWasFollowed) {
  SmoothingReach reach(SmoothingOptions{}, 30);
  const Corners still = square(300, 200, 100);
  EXPECT_TRUE(reach.needs_full_budget(false, still, still, kDt, kDepth,
                                      kFocal));  // a segment starts
  for (int k = 1; k <= 4; ++k) {
    EXPECT_TRUE(
        reach.needs_full_budget(true, still, still, kDt, kDepth, kFocal))
        << k;
  }
  EXPECT_FALSE(
      reach.needs_full_budget(true, still, still, kDt, kDepth, kFocal));
  EXPECT_FALSE(
      reach.needs_full_budget(true, still, still, kDt, kDepth, kFocal));
  // A jump starts a new segment.
  EXPECT_TRUE(reach.needs_full_budget(true, still, square(310, 200, 100), kDt,
                                      kDepth, kFocal));
  for (int k = 1; k <= 4; ++k) {
    EXPECT_TRUE(
        reach.needs_full_budget(true, still, still, kDt, kDepth, kFocal));
  }
  EXPECT_FALSE(
      reach.needs_full_budget(true, still, still, kDt, kDepth, kFocal));
}

// At 10 fps the window is min_half_window_frames = 2.2 frames: 3 followed.
TEST(PixelBudget, LowFrameRatesUseTheMinimumWindow) {
  SmoothingReach reach(SmoothingOptions{}, 10);
  const Corners still = square(300, 200, 100);
  EXPECT_TRUE(
      reach.needs_full_budget(false, still, still, 0.1, kDepth, kFocal));
  EXPECT_TRUE(reach.needs_full_budget(true, still, still, 0.1, kDepth, kFocal));
  EXPECT_TRUE(reach.needs_full_budget(true, still, still, 0.1, kDepth, kFocal));
  EXPECT_FALSE(
      reach.needs_full_budget(true, still, still, 0.1, kDepth, kFocal));
}

}  // namespace
}  // namespace pushlab
