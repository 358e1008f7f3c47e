#include "pushlab/track/tag_pose.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace pushlab {
namespace {

cv::Vec3d to_rvec(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  const Eigen::Vector3d v = aa.axis() * aa.angle();
  return {v.x(), v.y(), v.z()};
}

}  // namespace

std::vector<cv::Point2d> undistort_points(const CameraModel& camera,
                                          const std::vector<cv::Point2d>& px) {
  std::vector<cv::Point2d> out;
  if (px.empty()) return out;
  // Iterative undistortion; the default 5 iterations are not enough for
  // sub-0.01 px at the image border.
  cv::undistortPoints(
      px, out, camera.camera_matrix, camera.distortion, cv::noArray(),
      cv::noArray(),
      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50,
                       1e-12));
  return out;
}

std::vector<TagPose> tag_pose_candidates(
    const CameraModel& camera, const std::array<cv::Point2d, 4>& corners,
    double size_m) {
  const double s = size_m / 2;
  // det->p order; IPPE_SQUARE wants (-s,s),(s,s),(s,-s),(-s,-s): the same.
  const std::vector<cv::Point3d> object{
      {-s, s, 0}, {s, s, 0}, {s, -s, 0}, {-s, -s, 0}};
  const std::vector<cv::Point2d> normalised = undistort_points(
      camera, std::vector<cv::Point2d>(corners.begin(), corners.end()));
  std::vector<TagPose> poses;
  try {
    std::vector<cv::Mat> rvecs, tvecs;
    cv::solvePnPGeneric(object, normalised, cv::Matx33d::eye(), cv::noArray(),
                        rvecs, tvecs, false, cv::SOLVEPNP_IPPE_SQUARE);
    for (size_t i = 0; i < rvecs.size(); ++i) {
      cv::Matx33d r;
      cv::Rodrigues(rvecs[i], r);
      TagPose pose;
      cv::cv2eigen(r, pose.rotation);
      pose.translation =
          Eigen::Vector3d(tvecs[i].at<double>(0), tvecs[i].at<double>(1),
                          tvecs[i].at<double>(2));
      if (!pose.rotation.allFinite() || !pose.translation.allFinite() ||
          pose.translation.z() <= 0) {
        continue;
      }
      const std::vector<cv::Point2d> p =
          project_tag_points(camera, pose, object);
      double sum = 0;
      for (int c = 0; c < 4; ++c) {
        const cv::Point2d d = p[c] - corners[c];
        sum += d.dot(d);
      }
      pose.reproj_px = std::sqrt(sum / 4);
      poses.push_back(pose);
    }
  } catch (const cv::Exception&) {
    return {};  // degenerate quad: no pose rather than a crash
  }
  std::sort(poses.begin(), poses.end(), [](const TagPose& a, const TagPose& b) {
    return a.reproj_px < b.reproj_px;
  });
  return poses;
}

double rotation_angle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

std::vector<cv::Point2d> project_tag_points(
    const CameraModel& camera, const TagPose& pose,
    const std::vector<cv::Point3d>& points) {
  std::vector<cv::Point2d> out;
  const cv::Vec3d t(pose.translation.x(), pose.translation.y(),
                    pose.translation.z());
  cv::projectPoints(points, to_rvec(pose.rotation), t, camera.camera_matrix,
                    camera.distortion, out);
  return out;
}

}  // namespace pushlab
