#pragma once

#include <Eigen/Core>
#include <vector>

#include "pushlab/track/track.h"

namespace pushlab {

// What inter-frame video coding adds to the poses. A P or B frame is
// predicted from its neighbours and the encoder sends only as much residual
// as its quality allows, so while the tag moves the decoded image trails
// it by a fraction of a pixel that builds up over frames and shows in no
// residual of one frame; an intra frame is coded afresh. The jump of an
// intra frame's pose against its inter-coded neighbours is that error (the
// neighbours' error, the intra frame's own being the measurement's).
struct CodingError {
  // Per rotation axis (rad, object frame), then per position axis (m,
  // camera frame). Zero when no tracked frame is inter-coded; NaN when
  // fewer than min_intra intra frames have the neighbours to tell.
  Eigen::Matrix<double, 6, 1> sd = Eigen::Matrix<double, 6, 1>::Zero();
  long intra_frames = 0;  // intra frames the estimate rests on
  long inter_frames = 0;  // tracked frames that are inter-coded
};

// Per frame, whether the object moved since the last intra frame, by more
// than kMovedSd of the frame's sd in some coordinate: until it does, the
// codec predicts an unchanged image and adds nothing. Undetected intra
// frames leave the frames after them moved (not known).
inline constexpr double kMovedSd = 4;
std::vector<bool> moved_since_intra(const std::vector<TrackedFrame>& frames);

// At each intra frame of `measured` (the unsmoothed poses) with three
// tracked inter-coded frames on either side, consecutive, one of which
// moved (in `moving`, e.g. the smoothed track): the pose minus the local
// quadratic through those six (which follows the motion), squared, less
// the measurement variance of that difference; the mean over those intra
// frames is the coding's variance.
CodingError estimate_coding_error(const std::vector<TrackedFrame>& measured,
                                  const std::vector<TrackedFrame>& moving,
                                  long min_intra = 5);

// Adds the coding's variance to every tracked frame that moved since the
// last intra frame. Nothing when sd is zero or not known.
void add_coding_error(std::vector<TrackedFrame>& frames,
                      const CodingError& coding);

}  // namespace pushlab
