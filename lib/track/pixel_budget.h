#pragma once

// Which frames get the refinement's full pixel budget. Internal to the
// track stage.

#include <array>
#include <opencv2/core.hpp>

#include "pushlab/track/temporal_smoothing.h"

namespace pushlab {

// True when the tag moved between two consecutive detections (dt_s apart)
// by more than the smoothing follows within a segment: by the corners'
// centroid (across the view, at depth_m), their size (along it) or their
// turn in the image, against smooth_track's max_jump_mm + max_speed_mm_s
// dt and max_jump_deg + max_rate_deg_s dt.
bool outpaces_smoothing(const std::array<cv::Point2d, 4>& before,
                        const std::array<cv::Point2d, 4>& now, double dt_s,
                        double depth_m, double focal_px,
                        const SmoothingOptions& smoothing);

// The smaller budget of a high frame rate (refinement_pixels) relies on the
// smoothing averaging a frame with its neighbours over a half window each
// side. A frame that starts a segment, or follows one by fewer frames than
// a half window (after a gap, a jump, or motion faster than the smoothing
// follows: a hand-held camera), is not averaged so, and gets the full
// budget. Decided from past frames only, in frame order, so the result does
// not depend on threads.
class SmoothingReach {
 public:
  SmoothingReach(const SmoothingOptions& smoothing, double fps);

  // The next detected frame: `followed` when the last detection (its corners
  // `before`, dt_s earlier) is within the smoothing's max_gap_s. True: refine
  // on the full budget.
  bool needs_full_budget(bool followed,
                         const std::array<cv::Point2d, 4>& before,
                         const std::array<cv::Point2d, 4>& now, double dt_s,
                         double depth_m, double focal_px);

 private:
  SmoothingOptions smoothing_;
  long half_window_frames_;
  long run_ = 0;  // consecutive frames followed within one segment
};

}  // namespace pushlab
