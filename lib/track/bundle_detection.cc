#include "pushlab/track/bundle_detection.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace pushlab {

BundleDetectionStage::BundleDetectionStage(const Session& session,
                                           const TrackOptions& options,
                                           std::vector<BundleTagLayout> layout)
    : detector_(session.manifest.tag.family),
      camera_(session.camera),
      options_(options),
      layout_(std::move(layout)),
      tags_(layout_.size()),
      reach_(layout_.size(),
             SmoothingReach(options.smoothing, session.manifest.video.fps)) {}

// The window around the tags of the last frame, each moved by its last
// motion, and the corners the last bundle pose gives the tags facing the
// camera (a tag coming out from under a finger is then inside). Margins as
// the single tag's (tracker.cc); the decimation suits the smallest tag.
std::optional<cv::Rect> BundleDetectionStage::window(long index,
                                                     double& decimate) const {
  std::vector<cv::Point2d> points;
  double largest = 0, smallest = 1e9, motion = 0;
  for (const TagState& s : tags_) {
    if (!s.seen || index - s.frame != 1) continue;
    const cv::Point2d m = s.have_motion
                              ? centroid(s.corners) - centroid(s.previous)
                              : cv::Point2d(0, 0);
    motion = std::max(motion, cv::norm(m));
    for (const cv::Point2d& c : s.corners) points.push_back(c + m);
    largest = std::max(largest, side_px(s.corners));
    smallest = std::min(smallest, side_px(s.corners));
  }
  if (points.empty()) return std::nullopt;
  if (have_pose_ && index - last_pose_frame_ == 1) {
    for (const BundleTagLayout& tag : layout_) {
      TagPose pose;
      pose.rotation = last_pose_.rotation * tag.rotation;
      pose.translation =
          last_pose_.translation + last_pose_.rotation * tag.position;
      if (pose.translation.z() <= 0 ||
          pose.rotation.col(2).dot(pose.translation) <= 0) {
        continue;
      }
      const double s = tag.size_m / 2;
      for (const cv::Point2d& p : project_tag_points(
               camera_, pose,
               {{-s, s, 0}, {s, s, 0}, {s, -s, 0}, {-s, -s, 0}})) {
        points.push_back(p);
      }
    }
  }
  const double margin = std::max(24.0, 0.15 * largest) + 0.5 * motion;
  decimate = std::clamp(std::floor(smallest / 60), 2.0, 4.0);
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (const cv::Point2d& p : points) {
    x0 = std::min(x0, p.x), y0 = std::min(y0, p.y);
    x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  }
  x0 = std::max(x0 - margin, -1.0), y0 = std::max(y0 - margin, -1.0);
  x1 = std::min(x1 + margin, camera_.width + 1.0);
  y1 = std::min(y1 + margin, camera_.height + 1.0);
  return cv::Rect(
      cv::Point(static_cast<int>(x0), static_cast<int>(y0)),
      cv::Point(static_cast<int>(x1) + 1, static_cast<int>(y1) + 1));
}

void BundleDetectionStage::operator()(Token& token) {
  const cv::Mat1b image = grey_image(token.frame);
  const long index = token.frame.index;
  std::vector<TagView> views;
  double decimate = 0;
  const std::optional<cv::Rect> roi =
      options_.use_roi ? window(index, decimate) : std::nullopt;
  if (roi) views = select(detector_.detect(image, *roi, decimate), index);
  if (views.empty()) {
    // As for one tag: a bundle lost for under a second is searched for at
    // the decimation its smallest tag had.
    decimate = 0;
    if (options_.use_roi && have_detection_ &&
        token.frame.t - last_detection_t_ < 1.0) {
      double smallest = 1e9;
      for (const TagState& s : tags_) {
        if (s.seen) smallest = std::min(smallest, side_px(s.corners));
      }
      decimate = std::clamp(std::floor(smallest / 60), 2.0, 4.0);
    }
    views = select(detector_.detect(image, {}, decimate), index);
  }
  token.views = std::move(views);
  solve_planar(token);
  token.detected = !token.views.empty();
  if (!token.detected) return;
  for (TagView& view : token.views) {
    const TagState& s = tags_[view.layout_index];
    view.full_budget = reach_[view.layout_index].needs_full_budget(
        s.seen && token.frame.t - s.t <= options_.smoothing.max_gap_s,
        s.corners, view.detection.corners, token.frame.t - s.t,
        view.poses.front().translation.z(), camera_.fx());
  }
  remember(token);
}

// The best detection of each bundle id, with the single tag's margin and
// jump checks against that tag's last corners.
std::vector<TagView> BundleDetectionStage::select(
    const std::vector<TagDetection>& all, long index) {
  std::vector<TagView> views;
  for (const TagDetection& d : all) {
    const auto tag =
        std::find_if(layout_.begin(), layout_.end(),
                     [&](const BundleTagLayout& l) { return l.id == d.id; });
    if (tag == layout_.end()) {
      other_ids_.insert(d.id);
      continue;
    }
    const size_t k = static_cast<size_t>(tag - layout_.begin());
    const TagState& s = tags_[k];
    bool plausible = d.margin >= options_.min_margin;
    if (plausible && s.seen && index - s.frame <= options_.jump_memory_frames) {
      const double jump = cv::norm(centroid(d.corners) - centroid(s.corners));
      plausible = jump <= options_.max_jump_tag_sizes * side_px(s.corners) *
                              static_cast<double>(index - s.frame);
    }
    if (!plausible) {
      ++rejected_;
      continue;
    }
    auto same = std::find_if(views.begin(), views.end(), [&](const TagView& v) {
      return v.layout_index == k;
    });
    if (same == views.end()) {
      TagView view;
      view.layout_index = k;
      view.detection = d;
      views.push_back(std::move(view));
    } else if (d.margin > same->detection.margin) {
      same->detection = d;
    }
  }
  std::sort(views.begin(), views.end(), [](const TagView& a, const TagView& b) {
    return a.layout_index < b.layout_index;
  });
  return views;
}

// Each tag's planar solutions, the one nearer the reference rotation first:
// the consensus of the tags seen when there are two or more, else the
// bundle's last rotation. Refining only the first halves the time, as for
// one tag, unless there is no recent pose or the two are near-frontal.
void BundleDetectionStage::solve_planar(Token& token) {
  std::vector<TagView> kept;
  for (TagView& view : token.views) {
    const BundleTagLayout& tag = layout_[view.layout_index];
    view.poses =
        tag_pose_candidates(camera_, view.detection.corners, tag.size_m);
    if (view.poses.size() > 1 &&
        view.poses[1].reproj_px > std::max(4 * view.poses[0].reproj_px, 1.0)) {
      view.poses.resize(1);
    }
    if (!view.poses.empty()) kept.push_back(std::move(view));
  }
  token.views = std::move(kept);
  const bool recent = have_pose_ && token.frame.t - last_pose_t_ < 0.5;
  std::optional<Eigen::Matrix3d> reference;
  if (token.views.size() > 1) {
    std::vector<size_t> tags;
    std::vector<std::vector<Eigen::Matrix3d>> candidates;
    for (const TagView& view : token.views) {
      tags.push_back(view.layout_index);
      candidates.emplace_back();
      for (const TagPose& p : view.poses)
        candidates.back().push_back(p.rotation);
    }
    reference = consensus_bundle_rotation(layout_, tags, candidates);
  } else if (recent) {
    reference = last_pose_.rotation;
  }
  for (TagView& view : token.views) {
    if (view.poses.size() < 2 || !reference) continue;
    const Eigen::Matrix3d expected =
        *reference * layout_[view.layout_index].rotation;
    if (rotation_angle(view.poses[1].rotation, expected) <
        rotation_angle(view.poses[0].rotation, expected)) {
      std::swap(view.poses[0], view.poses[1]);
    }
    view.refine_all = !recent || rotation_angle(view.poses[0].rotation,
                                                view.poses[1].rotation) <
                                     options_.near_frontal_deg * M_PI / 180;
  }
}

// The tags' corners and the bundle pose of the largest tag's first solution,
// for the next frame's window and ordering.
void BundleDetectionStage::remember(const Token& token) {
  const long index = token.frame.index;
  const TagView* largest = nullptr;
  for (const TagView& view : token.views) {
    TagState& s = tags_[view.layout_index];
    s.have_motion = s.seen && index - s.frame == 1;
    s.previous = s.corners;
    s.seen = true;
    s.frame = index;
    s.t = token.frame.t;
    s.corners = view.detection.corners;
    if (largest == nullptr ||
        side_px(view.detection.corners) > side_px(largest->detection.corners)) {
      largest = &view;
    }
  }
  have_detection_ = true;
  last_detection_t_ = token.frame.t;
  const BundleTagLayout& tag = layout_[largest->layout_index];
  last_pose_.rotation =
      implied_bundle_rotation(tag, largest->poses[0].rotation);
  last_pose_.translation =
      largest->poses[0].translation - last_pose_.rotation * tag.position;
  have_pose_ = true;
  last_pose_frame_ = index;
  last_pose_t_ = token.frame.t;
}

}  // namespace pushlab
