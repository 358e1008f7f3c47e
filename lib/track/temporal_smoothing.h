#pragma once

#include <vector>

#include "pushlab/track/track.h"

namespace pushlab {

struct SmoothingOptions {
  double half_window_s = 0.15;  // local polynomial support, each side
  // ... but at least this many frame intervals: at low frame rates a window
  // fixed in seconds would hold one frame and smooth nothing.
  double min_half_window_frames = 2.2;
  int degree = 2;  // the object moves smoothly within a push
  // A segment (never smoothed across) ends at a gap longer than this or at a
  // jump larger than max_jump_deg + max_rate_deg_s * dt (or the same in mm).
  double max_gap_s = 0.25;
  double max_jump_deg = 2.0;
  double max_rate_deg_s = 30.0;
  double max_jump_mm = 2.0;
  double max_speed_mm_s = 30.0;
  // Read the scatter of the measurements about the smoothed track: inflate
  // every sd of a coordinate whose still frames say it is optimistic (never
  // deflate), and per smoothed frame how much of the errors its window
  // shares and the fit's bias (docs/methods.md section 1, "Calibration").
  // False: errors independent, no bias, no inflation.
  bool calibrate_sd = true;
};

// Local weighted polynomial regression over time, per segment of detected
// frames: rotations as rotation vectors relative to each frame's own
// measurement (weights per component from rotation_sd_rad), positions per
// coordinate. rotation_sd_rad becomes the precision of the smoothed value.
void smooth_track(std::vector<TrackedFrame>& frames,
                  const SmoothingOptions& options = {});
// The same when the caller holds the frames as measured already (`measured`
// equal to `frames` on entry): no second copy of a long track.
void smooth_track(std::vector<TrackedFrame>& frames,
                  const std::vector<TrackedFrame>& measured,
                  const SmoothingOptions& options);

// Start/end (exclusive) indices of the segments smooth_track works on.
std::vector<std::pair<size_t, size_t>> track_segments(
    const std::vector<TrackedFrame>& frames, const SmoothingOptions& options);

}  // namespace pushlab
