#pragma once

#include <vector>

#include "pushlab/io/camera_model.h"
#include "pushlab/track/bundle_pose.h"
#include "pushlab/track/tracker_token.h"

namespace pushlab {

// One frame's bundle pose from its tags' candidates.
struct BundleFrame {
  bool ok = false;
  // The bundle frame's pose and covariance (omega in the bundle frame, dt in
  // the camera frame), as one tag's candidate.
  Candidate fused;
  double reproj_px = 0;  // RMS over the corners of the tags used
  double margin = 0;     // the largest decision margin of the tags used
  long dropped = 0;      // tags left out as outliers (chi-square)
  bool refined = false;  // some tag used was refined (not corners alone)
};

// Per tag, the planar solution agreeing with the reference rotation (the
// consensus of the tags seen when two or more are, else the previous
// frame's, else the single tag's rule); then the tags fused, dropping each
// whose residual chi-square exceeds chi2_gate while two or more are left.
BundleFrame fuse_views(const std::vector<TagView>& views,
                       const std::vector<BundleTagLayout>& layout,
                       const CameraModel& camera,
                       const Eigen::Matrix3d* previous, double chi2_gate);

}  // namespace pushlab
