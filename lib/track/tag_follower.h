#pragma once

// Following the tag from frame to frame (issue 21): a frame whose previous
// frame was refined starts its refinement from that pose instead of from
// libapriltag's corners, which then confirm the track only every few frames
// and wherever following is in doubt.
// Internal to the track stage (tracker.cc).

#include <optional>

#include "pushlab/track/photometric_refinement.h"
#include "pushlab/track/tag_pose.h"
#include "pushlab/track/tracker_token.h"

namespace pushlab {

class TagFollower {
 public:
  // detect_every: frames from one detection to the next while following
  // (1: detect every frame, never follow).
  // fx: the camera's focal length (px).
  TagFollower(int detect_every, double fx)
      : detect_every_(detect_every), fx_(fx) {}

  // The start pose for frame `index`, or none when it must be detected:
  // the previous frame was not refined, or detect_every frames passed.
  std::optional<TagPose> start(long index) const;

  // Whether a refinement from `start` ended far enough from it to be
  // refined again from where it ended.
  bool moved(const PhotometricResult& result, const TagPose& start,
             double size_m) const;
  // Whether a refinement from `start` stands: finished, within a few
  // pixels of the start and fitting about as well as the last detected
  // frame's.
  bool accept(const PhotometricResult& result, const TagPose& start,
              double size_m) const;

  // The frame's kept candidate, detected (from corners) or followed.
  void keep(long index, const Candidate& kept, bool detected);
  // The frame has no refined pose.
  void lose() { have_last_ = false; }

 private:
  int detect_every_;
  double fx_;
  bool have_last_ = false;
  long last_index_ = 0;
  TagPose last_;
  int followed_ = 0;          // frames followed since the last detection
  double detected_cost_ = 0;  // of the last detected frame's refinement
};

}  // namespace pushlab
