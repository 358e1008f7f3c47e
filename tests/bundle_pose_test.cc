// Fusion of a tag bundle's per-tag poses (lib/track/bundle_pose.h) against
// closed forms: the information-weighted mean, exact layouts, outliers.

#include "pushlab/track/bundle_pose.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "pushlab/track/so3.h"

namespace pushlab {
namespace {

Eigen::Matrix3d rot_z(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

// A tag at the bundle origin ({} would leave Eigen members uninitialised).
BundleTagLayout at_origin(int id) {
  BundleTagLayout tag;
  tag.id = id;
  tag.size_m = 0.03;
  return tag;
}

Matrix6d diagonal(double rotation_var, double translation_var) {
  Matrix6d c = Matrix6d::Zero();
  c.diagonal() << rotation_var, rotation_var, rotation_var, translation_var,
      translation_var, translation_var;
  return c;
}

// Two tags at the bundle origin, seen rotated about the viewing axis by a1
// and a2 and at t1 and t2: rotations about one axis commute, so the fused
// angle and position are exactly the information-weighted means, and the
// covariance is the inverse of the summed information.
TEST(BundlePose, TwoTagsGiveTheInformationWeightedMean) {
  const std::vector<BundleTagLayout> layout{at_origin(1), at_origin(2)};
  const double a1 = 0.02, a2 = -0.01;
  const double v1 = 1e-4, v2 = 3e-4;  // rotation variances, rad^2
  const double w1 = 4e-6, w2 = 1e-6;  // translation variances, m^2
  const Eigen::Vector3d t1(0.01, 0.02, 0.30), t2(0.012, 0.017, 0.31);
  std::vector<TagMeasurement> m(2);
  m[0].layout_index = 0;
  m[0].pose.rotation = rot_z(a1);
  m[0].pose.translation = t1;
  m[0].covariance = diagonal(v1, w1);
  m[1].layout_index = 1;
  m[1].pose.rotation = rot_z(a2);
  m[1].pose.translation = t2;
  m[1].covariance = diagonal(v2, w2);
  const BundleFit fit = fuse_bundle(layout, m);
  ASSERT_TRUE(fit.ok);
  const double angle = (a1 / v1 + a2 / v2) / (1 / v1 + 1 / v2);  // 0.0125
  EXPECT_NEAR(rotation_angle(fit.pose.rotation, rot_z(angle)), 0, 1e-12);
  const Eigen::Vector3d t = (t1 / w1 + t2 / w2) / (1 / w1 + 1 / w2);
  EXPECT_NEAR((fit.pose.translation - t).norm(), 0, 1e-12);
  EXPECT_NEAR(fit.covariance(0, 0), 1 / (1 / v1 + 1 / v2), 1e-15);
  EXPECT_NEAR(fit.covariance(5, 5), 1 / (1 / w1 + 1 / w2), 1e-18);
  EXPECT_NEAR(fit.covariance(0, 5), 0, 1e-18);
  // Each tag's chi-square: its angle and position residuals over its own
  // variances.
  const double chi0 =
      std::pow(a1 - angle, 2) / v1 + (t1 - t).squaredNorm() / w1;
  EXPECT_NEAR(fit.chi2[0], chi0, 1e-9 * chi0);
}

// Tags at known layout poses seen without error give the bundle pose
// exactly, from any tag; the covariance of two equal tags a distance apart
// A rolling shutter's shear moves each tag's perturbation by G_k s: for two
// tags at the origin the fused change is the information-weighted mean of
// the G_k, and it is what refusing the moved measurements gives.
TEST(BundlePose, ShearSensitivityIsTheInformationWeightedMean) {
  const std::vector<BundleTagLayout> layout{at_origin(1), at_origin(2)};
  const double v1 = 1e-4, v2 = 3e-4, w1 = 4e-6, w2 = 1e-6;
  std::vector<TagMeasurement> m(2);
  m[0].layout_index = 0;
  m[0].pose.rotation = rot_z(0.02);
  m[0].pose.translation = Eigen::Vector3d(0.01, 0.02, 0.30);
  m[0].covariance = diagonal(v1, w1);
  m[1].layout_index = 1;
  m[1].pose.rotation = rot_z(-0.01);
  m[1].pose.translation = Eigen::Vector3d(0.012, 0.017, 0.31);
  m[1].covariance = diagonal(v2, w2);
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 2; ++c) {
      m[0].shear_sensitivity(r, c) = 10 * (r + 1) + c;
      m[1].shear_sensitivity(r, c) = -5 * (r + 1) + 3 * c;
    }
  }
  const BundleFit fit = fuse_bundle(layout, m);
  ASSERT_TRUE(fit.ok);
  for (int r = 0; r < 6; ++r) {
    const double a = r < 3 ? 1 / v1 : 1 / w1, b = r < 3 ? 1 / v2 : 1 / w2;
    for (int c = 0; c < 2; ++c) {
      const double mean = (a * m[0].shear_sensitivity(r, c) +
                           b * m[1].shear_sensitivity(r, c)) /
                          (a + b);
      EXPECT_NEAR(fit.shear_sensitivity(r, c), mean, 1e-6 * std::abs(mean))
          << r << "," << c;
    }
  }
  // Finite difference: move both measurements by G_k s and fuse again.
  const Eigen::Vector2d s(1e-6, -2e-6);
  std::vector<TagMeasurement> moved = m;
  for (TagMeasurement& k : moved) {
    const Eigen::Matrix<double, 6, 1> d = k.shear_sensitivity * s;
    k.pose.rotation = k.pose.rotation * exp_rotation(d.head<3>());
    k.pose.translation += d.tail<3>();
  }
  const BundleFit refit = fuse_bundle(layout, moved);
  ASSERT_TRUE(refit.ok);
  Eigen::Matrix<double, 6, 1> change;
  change.head<3>() =
      log_rotation(fit.pose.rotation.transpose() * refit.pose.rotation);
  change.tail<3>() = refit.pose.translation - fit.pose.translation;
  const Eigen::Matrix<double, 6, 1> predicted = fit.shear_sensitivity * s;
  // First order: a residual rotation of ~0.015 rad bends log's Jacobian by
  // about as much (0.3 % here).
  EXPECT_LT((change - predicted).norm(), 1e-2 * predicted.norm());
}

// is tighter in rotation about the axes the baseline spans.
TEST(BundlePose, ExactMeasurementsRecoverTheBundlePose) {
  BundleTagLayout a{0, 0.02, Eigen::Matrix3d::Identity(),
                    Eigen::Vector3d(-0.05, 0, 0)};
  BundleTagLayout b{1, 0.02, rot_z(M_PI / 2), Eigen::Vector3d(0.05, 0.01, 0)};
  const std::vector<BundleTagLayout> layout{a, b};
  const Eigen::Matrix3d rb =
      Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized())
          .toRotationMatrix();
  const Eigen::Vector3d tb(0.03, -0.02, 0.4);
  std::vector<TagMeasurement> m;
  for (size_t k = 0; k < 2; ++k) {
    TagMeasurement t;
    t.layout_index = k;
    t.pose.rotation = rb * layout[k].rotation;
    t.pose.translation = tb + rb * layout[k].position;
    t.covariance = diagonal(1e-4, 1e-6);
    m.push_back(t);
  }
  const BundleFit fit = fuse_bundle(layout, m);
  ASSERT_TRUE(fit.ok);
  EXPECT_NEAR(rotation_angle(fit.pose.rotation, rb), 0, 1e-12);
  EXPECT_NEAR((fit.pose.translation - tb).norm(), 0, 1e-12);
  EXPECT_NEAR(fit.chi2[0], 0, 1e-12);
  EXPECT_NEAR(fit.chi2[1], 0, 1e-12);
  // Each tag alone: rotation variance 1e-4; both: at most half of it.
  EXPECT_LE((fit.covariance.topLeftCorner<3, 3>().diagonal().maxCoeff()),
            0.5e-4 + 1e-12);
}

// Of four tags, one 10 sigma off is dropped and the others' mean is kept;
// three tags in line with each other stay, although their covariances are
// optimistic (chi-squares relative to the frame's median).
TEST(BundlePose, AnOutlierTagIsDropped) {
  std::vector<BundleTagLayout> layout;
  std::vector<TagMeasurement> m;
  for (int k = 0; k < 4; ++k) {
    layout.push_back(at_origin(k));
    TagMeasurement t;
    t.layout_index = static_cast<size_t>(k);
    t.pose.translation = Eigen::Vector3d(0, 0, 0.3);
    t.covariance = diagonal(1e-4, 1e-6);
    m.push_back(t);
  }
  m[0].pose.rotation = rot_z(0.001);
  m[1].pose.rotation = rot_z(-0.001);
  m[2].pose.rotation = rot_z(0);
  m[3].pose.rotation = rot_z(0.1);  // 10 sd
  const RobustBundleFit robust = fuse_bundle_robust(layout, m, 22.46);
  ASSERT_TRUE(robust.fit.ok);
  EXPECT_EQ(robust.dropped, 1);
  EXPECT_EQ(robust.kept, (std::vector<size_t>{0, 1, 2}));
  EXPECT_NEAR(rotation_angle(robust.fit.pose.rotation, rot_z(0)), 0, 1e-12);
  // Three tags 5 sd apart (chi-squares 27.8, 27.8, 11.1: over the plain
  // gate) are in line with each other: all kept.
  m.pop_back();
  m[0].pose.rotation = rot_z(0.05);
  m[1].pose.rotation = rot_z(-0.05);
  m[2].pose.translation.x() = 0.005;
  const RobustBundleFit spread = fuse_bundle_robust(layout, m, 22.46);
  EXPECT_EQ(spread.dropped, 0);
  // Their scatter widens the fused covariance by the reduced chi-square:
  // rotations 0.05 rad from their mean, x 5/3 and 10/3 mm, 12 dof.
  const double chi2 =
      2 * 0.05 * 0.05 / 1e-4 +
      (2 * std::pow(0.005 / 3, 2) + std::pow(0.01 / 3, 2)) / 1e-6;
  EXPECT_NEAR(spread.covariance_scale, chi2 / 12, 1e-9);
  EXPECT_NEAR(spread.fit.covariance(2, 2), 1e-4 / 3 * chi2 / 12, 1e-12);
  EXPECT_NEAR(spread.fit.covariance(3, 3), 1e-6 / 3 * chi2 / 12, 1e-14);
}

// The consensus picks, of two tags' mirror-ambiguous solutions, the pair
// that agrees.
TEST(BundlePose, ConsensusPicksTheAgreeingSolutions) {
  const std::vector<BundleTagLayout> layout{
      {0, 0.02, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()},
      {1, 0.02, rot_z(0.3), Eigen::Vector3d(0.04, 0, 0)}};
  const Eigen::Matrix3d truth =
      Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d mirror =
      Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const std::vector<std::vector<Eigen::Matrix3d>> candidates{
      {mirror, truth}, {truth * layout[1].rotation, mirror * rot_z(0.1)}};
  const Eigen::Matrix3d r =
      consensus_bundle_rotation(layout, {0, 1}, candidates);
  EXPECT_NEAR(rotation_angle(r, truth), 0, 1e-12);
}

TEST(BundlePose, SingleTagIsABundleOfOneAtTheOrigin) {
  SessionManifest::Tag tag;
  tag.id = 7;
  tag.size_m = 0.03;
  const std::vector<BundleTagLayout> one = bundle_layout(tag);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].id, 7);
  EXPECT_EQ(one[0].size_m, 0.03);
  EXPECT_TRUE(one[0].rotation.isIdentity());
  EXPECT_TRUE(one[0].position.isZero());
  tag.bundle = {{3, 0.02, {0.1, 0, 0}, {std::sqrt(0.5), 0, 0, std::sqrt(0.5)}}};
  const std::vector<BundleTagLayout> b = bundle_layout(tag);
  EXPECT_NEAR(rotation_angle(b[0].rotation, rot_z(M_PI / 2)), 0, 1e-12);
  EXPECT_EQ(b[0].position.x(), 0.1);
}

}  // namespace
}  // namespace pushlab
