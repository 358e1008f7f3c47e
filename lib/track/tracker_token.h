#pragma once

// The tracker's per-frame state on its way through the pipeline (internal to
// lib/track: tracker.cc and the bundle stages).

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "pushlab/io/video_source.h"
#include "pushlab/track/rolling_shutter.h"
#include "pushlab/track/tag_detector.h"
#include "pushlab/track/tag_pose.h"

namespace pushlab {

// One solution of the planar ambiguity, possibly refined.
struct Candidate {
  TagPose pose;
  // Of (omega, dt): rotation in the tag frame (rad), translation in the
  // camera frame (m).
  Eigen::Matrix<double, 6, 6> covariance =
      Eigen::Matrix<double, 6, 6>::Identity();
  // Refined only: the refinement's model-based covariance and its frame's
  // sandwich inflation (PhotometricResult).
  Eigen::Matrix<double, 6, 6> model_covariance =
      Eigen::Matrix<double, 6, 6>::Identity();
  double inflation = 1;
  // Refined with a rolling shutter only (PhotometricResult).
  ShearCorrection shear;
  double cost = 0;  // photometric cost per pixel (refined only)
  bool refined = false;
};

// One tag of a bundle seen in a frame.
struct TagView {
  size_t layout_index = 0;
  TagDetection detection;
  std::vector<TagPose> poses;  // planar solutions, the likelier first
  bool refine_all = true;
  bool full_budget = false;  // pixel_budget.h
  std::vector<Candidate> candidates;
};

// A frame on its way through the pipeline.
struct Token {
  Frame frame;
  bool detected = false;
  TagDetection detection;
  // Planar solutions from the corners, the one continuing the track first.
  std::vector<TagPose> poses;
  bool refine_all = true;  // no recent track: refine every solution
  // Refined on the full pixel budget: the smoothing will not average this
  // frame over a half window (pixel_budget.h).
  bool full_budget = false;
  // A rolling shutter: the shear the tag's motion since the previous frame
  // predicts (normalised image units per row), which the refinement models.
  Eigen::Vector2d shear = Eigen::Vector2d::Zero();
  std::vector<Candidate> candidates;
  // tag.bundle sessions: every bundle tag seen, instead of the fields above.
  std::vector<TagView> views;
};

// The frame as grey levels; a colour frame is converted once, in place
// (its decoder buffer goes back: the grey copy owns its pixels).
inline cv::Mat1b grey_image(Frame& frame) {
  if (frame.image.type() == CV_8UC1) return frame.image;
  cv::Mat1b grey;
  cv::cvtColor(frame.image, grey, cv::COLOR_BGR2GRAY);
  frame.image = grey;
  frame.pixels_owner.reset();
  return grey;
}

inline cv::Point2d centroid(const std::array<cv::Point2d, 4>& corners) {
  return 0.25 * (corners[0] + corners[1] + corners[2] + corners[3]);
}

inline double side_px(const std::array<cv::Point2d, 4>& corners) {
  double s = 0;
  for (int i = 0; i < 4; ++i) s += cv::norm(corners[i] - corners[(i + 1) % 4]);
  return s / 4;
}

}  // namespace pushlab
