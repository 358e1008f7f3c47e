#pragma once

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <vector>

#include "pushlab/io/camera_model.h"

namespace pushlab {

// A pose of the tag frame in the camera frame.
struct TagPose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double reproj_px = 0;  // RMS corner reprojection error (distorted image)
};

// Corners (OpenCV pixel convention) to undistorted normalised coordinates.
std::vector<cv::Point2d> undistort_points(const CameraModel& camera,
                                          const std::vector<cv::Point2d>& px);

// Both planar solutions of the 4-corner PnP (IPPE_SQUARE), best reprojection
// first. Corners in det->p order, OpenCV pixel convention, distorted image.
// Empty when OpenCV fails (degenerate quad).
std::vector<TagPose> tag_pose_candidates(
    const CameraModel& camera, const std::array<cv::Point2d, 4>& corners,
    double size_m);

// Angle between two rotations, rad.
double rotation_angle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

// Projects tag-frame points through the pose and the calibration.
std::vector<cv::Point2d> project_tag_points(
    const CameraModel& camera, const TagPose& pose,
    const std::vector<cv::Point3d>& points);

}  // namespace pushlab
