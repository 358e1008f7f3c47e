// lib/track/photometric_refinement on images drawn here with OpenCV (a
// supersampled perspective warp of a known cell pattern at a known pose, not
// lib/synth's renderer): from a start 1 deg and 1 mm off it returns to the
// true pose, and a far start or an image without the tag gives ok == false.
#include "pushlab/track/photometric_refinement.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "pushlab/track/rolling_shutter.h"

namespace pushlab {
namespace {

constexpr double kDeg = M_PI / 180;
constexpr double kSize = 0.04;  // quad edge, m
constexpr int kBlack = 40, kWhite = 200, kBackground = 120;

CameraModel test_camera() {
  CameraModel camera;
  camera.width = 640;
  camera.height = 480;
  camera.camera_matrix = cv::Matx33d(600, 0, 319.5, 0, 600, 239.5, 0, 0, 1);
  camera.distortion = {0, 0, 0, 0, 0};
  return camera;
}

// A tag36h11-like layout: a white outer ring, the black quad border and an
// asymmetric 6x6 payload (no rotation of it matches itself).
TagTemplate test_template() {
  TagTemplate tag;
  tag.total_width = 10;
  tag.width_at_border = 8;
  tag.border_start = 1;
  tag.cells = cv::Mat1s(10, 10, static_cast<short>(1));
  const char* payload[6] = {"101100", "011010", "110001",
                            "001111", "100110", "010011"};
  for (int row = 1; row < 9; ++row) {
    for (int col = 1; col < 9; ++col) {
      const bool inside = row > 1 && row < 8 && col > 1 && col < 8;
      tag.cells(row, col) = inside && payload[row - 2][col - 2] == '1';
    }
  }
  return tag;
}

TagPose make_pose(const Eigen::Vector3d& axis_angle,
                  const Eigen::Vector3d& translation) {
  TagPose pose;
  pose.rotation =
      Eigen::AngleAxisd(axis_angle.norm(), axis_angle.normalized()).matrix();
  pose.translation = translation;
  return pose;
}

// The tag's image at the pose: cell (row, col) spans tag-frame x in
// [(col - 5) c, (col - 4) c), y likewise by row, c = kSize / 8. Drawn at 4x
// resolution, averaged down, then blurred like a lens.
cv::Mat1b draw_tag(const CameraModel& camera, const TagTemplate& tag,
                   const TagPose& pose, double noise_sd) {
  constexpr int kTexel = 32;  // texture pixels per cell
  constexpr int kSuper = 4;
  const int n = tag.total_width;
  cv::Mat1b texture(n * kTexel, n * kTexel);
  for (int y = 0; y < texture.rows; ++y) {
    for (int x = 0; x < texture.cols; ++x) {
      texture(y, x) = tag.cells(y / kTexel, x / kTexel) > 0 ? kWhite : kBlack;
    }
  }
  const double cell = kSize / tag.width_at_border;
  // Texture pixel centre (i, j) -> tag plane (x, y, 1).
  Eigen::Matrix3d texture_to_plane;
  texture_to_plane << cell / kTexel, 0, (0.5 / kTexel - 0.5 * n) * cell, 0,
      cell / kTexel, (0.5 / kTexel - 0.5 * n) * cell, 0, 0, 1;
  Eigen::Matrix3d plane_to_camera;
  plane_to_camera.col(0) = pose.rotation.col(0);
  plane_to_camera.col(1) = pose.rotation.col(1);
  plane_to_camera.col(2) = pose.translation;
  Eigen::Matrix3d k;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) k(r, c) = camera.camera_matrix(r, c);
  }
  // Image pixel (x, y) -> supersampled pixel whose block is centred there.
  Eigen::Matrix3d to_super;
  to_super << kSuper, 0, 0.5 * (kSuper - 1), 0, kSuper, 0.5 * (kSuper - 1), 0,
      0, 1;
  const Eigen::Matrix3d h = to_super * k * plane_to_camera * texture_to_plane;
  cv::Matx33d warp;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) warp(r, c) = h(r, c);
  }
  cv::Mat1b super;
  cv::warpPerspective(texture, super, warp,
                      cv::Size(camera.width * kSuper, camera.height * kSuper),
                      cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                      cv::Scalar(kBackground));
  cv::Mat1b image;
  cv::resize(super, image, cv::Size(camera.width, camera.height), 0, 0,
             cv::INTER_AREA);
  cv::GaussianBlur(image, image, cv::Size(0, 0), 0.7);
  if (noise_sd > 0) {
    cv::Mat1f noise(image.size());
    cv::RNG rng(12345);
    rng.fill(noise, cv::RNG::NORMAL, 0, noise_sd);
    cv::Mat1f sum;
    image.convertTo(sum, CV_32F);
    sum += noise;
    sum.convertTo(image, CV_8U);  // rounds and saturates
  }
  return image;
}

double angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

class PhotometricRefinementTest : public ::testing::Test {
 protected:
  const CameraModel camera_ = test_camera();
  const TagTemplate tag_ = test_template();
  const TagPose truth_ = make_pose(Eigen::Vector3d(0.35, -0.2, 0.4),
                                   Eigen::Vector3d(0.012, -0.008, 0.25));
  // 1 deg about a tilt axis and 1 mm off along every axis.
  const TagPose start_ = [this] {
    TagPose pose = truth_;
    pose.rotation =
        truth_.rotation *
        Eigen::AngleAxisd(1 * kDeg, Eigen::Vector3d(1, 1, 0).normalized());
    pose.translation += Eigen::Vector3d(1e-3, -1e-3, 1e-3) / std::sqrt(3.0);
    return pose;
  }();
};

TEST_F(PhotometricRefinementTest, ConvergesBackToTheTruePose) {
  const cv::Mat1b image = draw_tag(camera_, tag_, truth_, 2.0);
  const PhotometricRefiner refiner(camera_, tag_, kSize);
  ASSERT_NEAR(angle_between(start_.rotation, truth_.rotation), 1 * kDeg, 1e-9);
  ASSERT_NEAR((start_.translation - truth_.translation).norm(), 1e-3, 1e-9);

  const PhotometricResult result = refiner.refine(image, start_);
  ASSERT_TRUE(result.ok);
  EXPECT_LT(angle_between(result.pose.rotation, truth_.rotation), 0.1 * kDeg);
  EXPECT_LT((result.pose.translation - truth_.translation).norm(), 0.1e-3);
  EXPECT_GT(result.pixels, 200);
  // The drawn noise (2 grey levels) plus rounding, not a misfit.
  EXPECT_LT(result.residual_sd, 4.0);
  EXPECT_GT(result.blur_px, 0.3);
  EXPECT_LT(result.blur_px, 2.0);
  // A covariance: symmetric positive definite, well below 1 deg^2.
  const Eigen::Matrix3d cov = result.rotation_covariance();
  EXPECT_LT((cov - cov.transpose()).norm(), 1e-9 * cov.norm());
  EXPECT_GT(cov.ldlt().vectorD().minCoeff(), 0);
  EXPECT_LT(cov.trace(), 1 * kDeg * kDeg);
}

// A neighbourhood of the start changes nothing for a refinement that stays
// in it, and stops one whose first round already ends well outside: the
// start is 1 deg (0.0175 rad) from the truth the refinement walks to.
TEST_F(PhotometricRefinementTest,
       FirstRoundOutsideTheStartsNeighbourhoodStops) {
  const cv::Mat1b image = draw_tag(camera_, tag_, truth_, 2.0);
  const PhotometricRefiner refiner(camera_, tag_, kSize);
  const PhotometricResult free = refiner.refine(image, start_);
  ASSERT_TRUE(free.ok);
  ASSERT_FALSE(free.stopped_outside_start);

  const StartNeighbourhood wide{0.1, 0.2 * kSize};
  const PhotometricResult inside = refiner.refine(image, start_, {}, &wide);
  ASSERT_TRUE(inside.ok);
  EXPECT_FALSE(inside.stopped_outside_start);
  EXPECT_TRUE(inside.pose.rotation == free.pose.rotation);
  EXPECT_TRUE(inside.pose.translation == free.pose.translation);
  EXPECT_TRUE(wide.contains(start_, inside.pose));

  // 0.1 deg: 1 deg is beyond it by more than the stopping margin (0.01 rad).
  const StartNeighbourhood narrow{0.1 * kDeg, 0.2 * kSize};
  const PhotometricResult stopped = refiner.refine(image, start_, {}, &narrow);
  EXPECT_FALSE(stopped.ok);
  EXPECT_TRUE(stopped.stopped_outside_start);

  // Not stopping runs it to the end: the same pose as with no
  // neighbourhood, which the caller then finds outside it.
  PhotometricOptions run_on;
  run_on.stop_outside_start = false;
  const PhotometricRefiner full(camera_, tag_, kSize, run_on);
  const PhotometricResult ended = full.refine(image, start_, {}, &narrow);
  ASSERT_TRUE(ended.ok);
  EXPECT_FALSE(ended.stopped_outside_start);
  EXPECT_TRUE(ended.pose.rotation == free.pose.rotation);
  EXPECT_FALSE(narrow.contains(start_, ended.pose));
  EXPECT_NEAR(angle_between(ended.pose.rotation, start_.rotation), 1 * kDeg,
              0.1 * kDeg);
}

TEST_F(PhotometricRefinementTest, StartAtTheTruthStaysThere) {
  const cv::Mat1b image = draw_tag(camera_, tag_, truth_, 0.0);
  const PhotometricRefiner refiner(camera_, tag_, kSize);
  const PhotometricResult result = refiner.refine(image, truth_);
  ASSERT_TRUE(result.ok);
  EXPECT_LT(angle_between(result.pose.rotation, truth_.rotation), 0.05 * kDeg);
  EXPECT_LT((result.pose.translation - truth_.translation).norm(), 0.05e-3);
}

TEST_F(PhotometricRefinementTest, ImageWithoutTheTagIsNotOk) {
  const PhotometricRefiner refiner(camera_, tag_, kSize);
  cv::Mat1b blank(camera_.height, camera_.width,
                  static_cast<uchar>(kBackground));
  EXPECT_FALSE(refiner.refine(blank, start_).ok);
  // A wrong-sized image is refused too.
  const cv::Mat1b small(240, 320, static_cast<uchar>(kBackground));
  EXPECT_FALSE(refiner.refine(small, start_).ok);
}

// The header's contract: a start whose template lands more than a cell off
// the tag's pattern gives ok == false, not a pose fitted to the wrong pixels.
TEST_F(PhotometricRefinementTest, FarStartIsNotOk) {
  const cv::Mat1b image = draw_tag(camera_, tag_, truth_, 2.0);
  const PhotometricRefiner refiner(camera_, tag_, kSize);
  const double cell = kSize / tag_.width_at_border;
  for (const Eigen::Vector3d& shift :
       {Eigen::Vector3d(1.6 * cell, -1.6 * cell, 0),
        Eigen::Vector3d(10 * cell, 6 * cell, 0)}) {
    TagPose far = truth_;
    far.translation += shift;
    far.rotation =
        truth_.rotation *
        Eigen::AngleAxisd(10 * kDeg, Eigen::Vector3d(0.3, 1, 0).normalized());
    const PhotometricResult result = refiner.refine(image, far);
    EXPECT_FALSE(result.ok)
        << "shift " << shift.transpose() << ": pose off by "
        << angle_between(result.pose.rotation, truth_.rotation) / kDeg
        << " deg presented as good";
  }
}

}  // namespace
}  // namespace pushlab

namespace pushlab {
namespace {

// A rolling shutter: row r of the image is drawn at the pose the tag has
// when that row is read, (r - cy) line delays after the principal row,
// moving at v (m/s, camera frame); bands of 2 rows share a pose. The
// refinement's shear sensitivity, given the tag's image velocity, moves its
// pose to the principal row's time (the truth): without it the shear
// passes for a tilt.
TEST_F(PhotometricRefinementTest, RollingShutterShearIsUndoneByTheSensitivity) {
  CameraModel camera = camera_;
  camera.line_delay_s = 1 / (30.0 * camera.height);
  const Eigen::Vector3d velocity(0.06, 0.025, 0);  // ~1 px of shear
  cv::Mat1b image = draw_tag(camera, tag_, truth_, 0);
  for (int band = 150; band < 290; band += 2) {  // the tag: rows 172-268
    TagPose pose = truth_;
    pose.translation +=
        velocity * ((band + 0.5 - camera.cy()) * camera.line_delay_s);
    const cv::Mat1b drawn = draw_tag(camera, tag_, pose, 0);
    drawn.rowRange(band, band + 2).copyTo(image.rowRange(band, band + 2));
  }
  const PhotometricRefiner refiner(camera, tag_, kSize);
  const PhotometricResult r = refiner.refine(image, start_);
  ASSERT_TRUE(r.ok);
  // d(x/z)/dt, the tag centre's image velocity.
  const Eigen::Vector3d& t = truth_.translation;
  const Eigen::Vector2d image_velocity(
      (velocity.x() * t.z() - t.x() * velocity.z()) / (t.z() * t.z()),
      (velocity.y() * t.z() - t.y() * velocity.z()) / (t.z() * t.z()));
  Eigen::Matrix3d rotation = r.pose.rotation;
  Eigen::Vector3d position = r.pose.translation;
  move_to_principal_row(
      rotation, position,
      r.shear.sensitivity * (image_velocity * camera.line_delay_s),
      Eigen::Vector3d::Zero());
  const double before = angle_between(r.pose.rotation, truth_.rotation);
  const double after = angle_between(rotation, truth_.rotation);
  const double moved_before = (r.pose.translation - t).norm();
  const double moved_after = (position - t).norm();
  std::printf("rotation error %.4f -> %.4f deg, position %.4f -> %.4f mm\n",
              before / kDeg, after / kDeg, moved_before * 1e3,
              moved_after * 1e3);
  EXPECT_GT(before, 0.3 * kDeg);  // the shear matters
  // First order in the shear: ~3 % of it is left at this speed (at twice
  // it ~7 %).
  EXPECT_LT(after, 0.1 * before);
  EXPECT_LT(after, 0.1 * kDeg);
  EXPECT_LT(moved_after, 0.1 * moved_before);
  // Without a line delay there is no sensitivity.
  EXPECT_EQ(PhotometricRefiner(camera_, tag_, kSize)
                .refine(image, start_)
                .shear.sensitivity.norm(),
            0);
}

}  // namespace
}  // namespace pushlab
