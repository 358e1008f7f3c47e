#pragma once

#include <optional>
#include <set>
#include <vector>

#include "pushlab/io/session.h"
#include "pushlab/track/bundle_pose.h"
#include "pushlab/track/pixel_budget.h"
#include "pushlab/track/tag_detector.h"
#include "pushlab/track/tracker.h"
#include "pushlab/track/tracker_token.h"

namespace pushlab {

// Serial detection for a tag bundle: every bundle tag of the frame, searched
// in a window around where the bundle was (the last corners and the tags the
// last pose puts in view), else in the whole frame; each tag's planar
// solutions, ordered by the bundle's last rotation or the tags' consensus.
class BundleDetectionStage {
 public:
  BundleDetectionStage(const Session& session, const TrackOptions& options,
                       std::vector<BundleTagLayout> layout);

  void operator()(Token& token);

  std::vector<int> other_ids() const {
    return std::vector<int>(other_ids_.begin(), other_ids_.end());
  }
  long rejected() const { return rejected_; }
  const TagFamily& family() const { return detector_.family(); }

 private:
  // The last state of one bundle tag.
  struct TagState {
    bool seen = false;
    long frame = 0;
    double t = 0;
    std::array<cv::Point2d, 4> corners;
    bool have_motion = false;  // previous from the frame before
    std::array<cv::Point2d, 4> previous;
  };

  std::optional<cv::Rect> window(long index, double& decimate) const;
  std::vector<TagView> select(const std::vector<TagDetection>& all, long index);
  void solve_planar(Token& token);
  void remember(const Token& token);

  TagDetector detector_;
  CameraModel camera_;
  TrackOptions options_;
  std::vector<BundleTagLayout> layout_;
  std::vector<TagState> tags_;
  std::vector<SmoothingReach> reach_;  // per tag of layout_
  double last_detection_t_ = 0;
  bool have_detection_ = false;
  // The bundle pose from the last frame's corners (planar, unrefined).
  bool have_pose_ = false;
  TagPose last_pose_;
  long last_pose_frame_ = 0;
  double last_pose_t_ = 0;
  std::set<int> other_ids_;
  long rejected_ = 0;
};

}  // namespace pushlab
