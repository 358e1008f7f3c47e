#pragma once

#include <vector>

#include "pushlab/track/temporal_smoothing.h"
#include "pushlab/track/track.h"

namespace pushlab {

// Rejects excursions: runs of at most max_frames detections that jump away
// from a longer run beside them (a segment split by a jump, not a gap, in
// track_segments' terms). At the onset of an occlusion the finger pulls the
// corners and a detection still passes the margin and window tests, 5-20
// deg off, just before the tag is lost; no real push turns the object that
// far in a frame and back out of view. A short run between two runs is
// kept when it lies on the way from one to the other (a fast move, as a
// hand-held camera makes). Rejected frames become undetected.
// Returns how many were rejected.
long reject_excursions(std::vector<TrackedFrame>& frames,
                       const SmoothingOptions& options, size_t max_frames = 2);

}  // namespace pushlab
