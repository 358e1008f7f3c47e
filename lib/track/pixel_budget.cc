#include "pushlab/track/pixel_budget.h"

#include <algorithm>
#include <cmath>

#include "pushlab/track/tracker_token.h"

namespace pushlab {
namespace {

// The mean turn of the two diagonals, in radians.
double image_turn(const std::array<cv::Point2d, 4>& before,
                  const std::array<cv::Point2d, 4>& now) {
  double turn = 0;
  for (int k = 0; k < 2; ++k) {
    const cv::Point2d a = before[k + 2] - before[k];
    const cv::Point2d b = now[k + 2] - now[k];
    turn += std::abs(std::atan2(a.x * b.y - a.y * b.x, a.dot(b)));
  }
  return turn / 2;
}

}  // namespace

bool outpaces_smoothing(const std::array<cv::Point2d, 4>& before,
                        const std::array<cv::Point2d, 4>& now, double dt_s,
                        double depth_m, double focal_px,
                        const SmoothingOptions& smoothing) {
  if (!(dt_s > 0) || !(depth_m > 0) || !(focal_px > 0)) return false;
  const double mm_per_px = 1e3 * depth_m / focal_px;
  const double across_mm =
      cv::norm(centroid(now) - centroid(before)) * mm_per_px;
  const double side = side_px(before);
  const double along_mm =
      side > 0 ? 1e3 * depth_m * std::abs(side_px(now) - side) / side : 0;
  const double moved_mm = std::hypot(across_mm, along_mm);
  const double turned_deg = image_turn(before, now) * 180 / M_PI;
  return moved_mm > smoothing.max_jump_mm + smoothing.max_speed_mm_s * dt_s ||
         turned_deg > smoothing.max_jump_deg + smoothing.max_rate_deg_s * dt_s;
}

SmoothingReach::SmoothingReach(const SmoothingOptions& smoothing, double fps)
    : smoothing_(smoothing),
      half_window_frames_(static_cast<long>(
          std::ceil(std::max(smoothing.min_half_window_frames,
                             fps > 0 ? smoothing.half_window_s * fps : 0.0)))) {
}

bool SmoothingReach::needs_full_budget(bool followed,
                                       const std::array<cv::Point2d, 4>& before,
                                       const std::array<cv::Point2d, 4>& now,
                                       double dt_s, double depth_m,
                                       double focal_px) {
  const bool same_segment =
      followed &&
      !outpaces_smoothing(before, now, dt_s, depth_m, focal_px, smoothing_);
  run_ = same_segment ? run_ + 1 : 0;
  return run_ < half_window_frames_;
}

}  // namespace pushlab
