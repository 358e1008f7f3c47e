// lib/track/tag_pose: corners projected here from a known pose through a
// known camera give that pose back; the second planar solution, the helpers
// and degenerate quads.
#include "pushlab/track/tag_pose.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>
#include <vector>

namespace pushlab {
namespace {

constexpr double kSize = 0.04;

CameraModel camera(bool distorted) {
  CameraModel c;
  c.width = 640;
  c.height = 480;
  c.camera_matrix = cv::Matx33d(610, 0, 331.5, 0, 605, 236.25, 0, 0, 1);
  if (distorted) c.distortion = {-0.21, 0.08, 0.0012, -0.0007, -0.01};
  return c;
}

// The tag's quad corners in det->p order: tag frame (-s/2,+s/2), (+,+),
// (+,-), (-,-).
std::vector<cv::Point3d> quad(double size) {
  const double s = size / 2;
  return {{-s, s, 0}, {s, s, 0}, {s, -s, 0}, {-s, -s, 0}};
}

std::array<cv::Point2d, 4> project(const CameraModel& c, const cv::Vec3d& rvec,
                                   const cv::Vec3d& tvec) {
  std::vector<cv::Point2d> px;
  cv::projectPoints(quad(kSize), rvec, tvec, c.camera_matrix, c.distortion, px);
  return {px[0], px[1], px[2], px[3]};
}

Eigen::Matrix3d to_eigen(const cv::Vec3d& rvec) {
  cv::Matx33d r;
  cv::Rodrigues(rvec, r);
  Eigen::Matrix3d e;
  cv::cv2eigen(r, e);
  return e;
}

// RMS distance of the pose's projected corners to `corners`, computed here.
double rms_reprojection(const CameraModel& c, const TagPose& pose,
                        const std::array<cv::Point2d, 4>& corners) {
  cv::Matx33d r;
  cv::eigen2cv(pose.rotation, r);
  cv::Vec3d rvec;
  cv::Rodrigues(r, rvec);
  const cv::Vec3d t(pose.translation.x(), pose.translation.y(),
                    pose.translation.z());
  std::vector<cv::Point2d> px;
  cv::projectPoints(quad(kSize), rvec, t, c.camera_matrix, c.distortion, px);
  double sum = 0;
  for (int k = 0; k < 4; ++k) {
    const cv::Point2d d = px[k] - corners[k];
    sum += d.dot(d);
  }
  return std::sqrt(sum / 4);
}

double angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  // Independent of rotation_angle: from the trace.
  const double c = ((a.transpose() * b).trace() - 1) / 2;
  return std::acos(std::clamp(c, -1.0, 1.0));
}

void expect_pose_recovered(bool distorted) {
  const CameraModel c = camera(distorted);
  const cv::Vec3d rvec(0.35, -0.25, 0.6), tvec(0.03, -0.02, 0.28);
  const std::array<cv::Point2d, 4> corners = project(c, rvec, tvec);
  const std::vector<TagPose> poses = tag_pose_candidates(c, corners, kSize);
  ASSERT_EQ(poses.size(), 2u);
  const TagPose& best = poses[0];
  EXPECT_LT(angle_between(best.rotation, to_eigen(rvec)), 1e-7);
  EXPECT_NEAR(best.translation.x(), tvec[0], 1e-8);
  EXPECT_NEAR(best.translation.y(), tvec[1], 1e-8);
  EXPECT_NEAR(best.translation.z(), tvec[2], 1e-8);
  EXPECT_LT(best.reproj_px, 1e-5);
  EXPECT_NEAR(best.reproj_px, rms_reprojection(c, best, corners), 1e-9);

  // The other planar solution: in front of the camera, a different
  // rotation, worse but honestly reported reprojection.
  const TagPose& other = poses[1];
  EXPECT_GT(other.translation.z(), 0);
  EXPECT_GT(angle_between(other.rotation, best.rotation), 0.01);
  EXPECT_GE(other.reproj_px, best.reproj_px);
  EXPECT_NEAR(other.reproj_px, rms_reprojection(c, other, corners), 1e-9);
  EXPECT_NEAR((other.rotation.transpose() * other.rotation -
               Eigen::Matrix3d::Identity())
                  .norm(),
              0, 1e-9);
}

TEST(TagPose, RecoversKnownPoseWithoutDistortion) {
  expect_pose_recovered(false);
}

TEST(TagPose, RecoversKnownPoseWithDistortion) { expect_pose_recovered(true); }

TEST(TagPose, NoisyCornersGiveNearbyPose) {
  const CameraModel c = camera(true);
  const cv::Vec3d rvec(-0.2, 0.15, 2.5), tvec(-0.04, 0.01, 0.22);
  std::array<cv::Point2d, 4> corners = project(c, rvec, tvec);
  const double noise[4][2] = {
      {0.1, -0.05}, {-0.08, 0.1}, {0.05, 0.07}, {-0.1, -0.1}};
  for (int k = 0; k < 4; ++k)
    corners[k] += cv::Point2d(noise[k][0], noise[k][1]);
  const std::vector<TagPose> poses = tag_pose_candidates(c, corners, kSize);
  ASSERT_FALSE(poses.empty());
  // 0.1 px on a ~90 px quad at 0.22 m: well under a millimetre.
  EXPECT_LT((poses[0].translation - Eigen::Vector3d(tvec[0], tvec[1], tvec[2]))
                .norm(),
            1e-3);
  EXPECT_LT(poses[0].reproj_px, 0.2);
  EXPECT_NEAR(poses[0].reproj_px, rms_reprojection(c, poses[0], corners), 1e-9);
}

TEST(TagPose, DegenerateQuadGivesNoPose) {
  const CameraModel c = camera(false);
  const cv::Point2d p(320, 240);
  EXPECT_TRUE(tag_pose_candidates(c, {p, p, p, p}, kSize).empty());
}

TEST(TagPose, UndistortPointsInvertsTheDistortionModel) {
  const CameraModel c = camera(true);
  const std::vector<cv::Point3d> rays = {
      {0.0, 0.0, 1}, {0.3, -0.2, 1}, {-0.45, 0.33, 1}};
  std::vector<cv::Point2d> px;
  cv::projectPoints(rays, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0),
                    c.camera_matrix, c.distortion, px);
  const std::vector<cv::Point2d> normalised = undistort_points(c, px);
  ASSERT_EQ(normalised.size(), rays.size());
  for (size_t k = 0; k < rays.size(); ++k) {
    EXPECT_NEAR(normalised[k].x, rays[k].x, 1e-9) << k;
    EXPECT_NEAR(normalised[k].y, rays[k].y, 1e-9) << k;
  }
  EXPECT_TRUE(undistort_points(c, {}).empty());
}

TEST(TagPose, RotationAngleAndProjection) {
  const Eigen::Matrix3d a =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 2).normalized())
          .toRotationMatrix();
  const Eigen::Matrix3d b =
      a * Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_NEAR(rotation_angle(a, b), 0.7, 1e-12);
  EXPECT_NEAR(rotation_angle(a, a), 0, 1e-12);

  // Pinhole by hand: u = fx X / Z + cx.
  const CameraModel c = camera(false);
  TagPose pose;
  pose.translation = Eigen::Vector3d(0.01, -0.02, 0.5);
  const std::vector<cv::Point2d> px =
      project_tag_points(c, pose, {{0.02, 0.02, 0}, {0, 0, 0.1}});
  ASSERT_EQ(px.size(), 2u);
  EXPECT_NEAR(px[0].x, 610 * 0.03 / 0.5 + 331.5, 1e-9);
  EXPECT_NEAR(px[0].y, 605 * 0.0 / 0.5 + 236.25, 1e-9);
  EXPECT_NEAR(px[1].x, 610 * 0.01 / 0.6 + 331.5, 1e-9);
  EXPECT_NEAR(px[1].y, 605 * -0.02 / 0.6 + 236.25, 1e-9);
}

}  // namespace
}  // namespace pushlab
