#pragma once

#include <functional>

#include "pushlab/io/session.h"
#include "pushlab/track/temporal_smoothing.h"
#include "pushlab/track/track.h"

namespace pushlab {

struct TrackOptions {
  int jobs = 0;         // threads for decode + detection + refinement; 0: all
  bool use_roi = true;  // search a window around the expected tag first
  bool refine = true;   // photometric refinement on the whole tag pattern
  bool smooth = true;   // local polynomial smoothing over time
  // A detection of the object's id below this decision margin, or further
  // than max_jump_tag_sizes tag edges per frame from the last accepted one
  // (within jump_memory_frames), is rejected.
  double min_margin = 25;
  double max_jump_tag_sizes = 0.5;
  int jump_memory_frames = 5;
  // Both planar solutions are refined when they are closer than this.
  double near_frontal_deg = 10;
  // A refinement whose first round already ends outside its start's
  // neighbourhood is stopped there (PhotometricOptions::stop_outside_start);
  // false runs it to the end, to be discarded the same.
  bool stop_refinement_outside_start = true;
  // tag.bundle: a tag whose pose residual against the fused bundle pose has
  // a chi-square (6 dof) above this is left out of that frame.
  double bundle_chi2_gate = 22.46;  // 99.9 % point
  SmoothingOptions smoothing;
  // Refinement pixels per frame. The smoothing averages over a window fixed
  // in time, so a high frame rate puts more frames in it: the budget is
  // max_pixels for a window of smoothing.min_half_window_frames frames and
  // shrinks in proportion to the frames in the window (never below
  // min_pixels), keeping the pixels per window, and the smoothed precision,
  // what they are at low rates. Frames the smoothing will not average over
  // a half window get max_pixels (pixel_budget.h).
  int max_pixels = 2000;
  int min_pixels = 600;
};

// The per-frame pixel budget of the refinement at the given frame rate.
int refinement_pixels(const TrackOptions& options, double fps);

// frames done, frames expected (0 if unknown)
using ProgressCallback = std::function<void(long, long)>;

// Re-tracks the object's tag through the session's video, streaming (a
// bounded number of frames in flight). Poses do not depend on jobs or
// use_roi beyond numerical noise. Throws InputError when the tag is never
// detected (naming the id sought and the ids seen) or the video cannot be
// read; a video that breaks off part-way gives the frames up to the break,
// broke_off and a warning.
Track track_video(const Session& session, const TrackOptions& options = {},
                  const ProgressCallback& progress = {});

}  // namespace pushlab
