#pragma once

#include <Eigen/Core>
#include <vector>

#include "pushlab/io/session_manifest.h"
#include "pushlab/track/tag_pose.h"

namespace pushlab {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

// A tag of a bundle: its frame in the bundle frame (tag.bundle).
struct BundleTagLayout {
  int id = 0;
  double size_m = 0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

// The manifest's bundle, or its single tag as a bundle of one at the origin.
std::vector<BundleTagLayout> bundle_layout(const SessionManifest::Tag& tag);

// One tag's measured pose in the camera frame with the covariance of its
// perturbation (omega, dt): R Exp(omega), omega in the tag frame, and
// t + dt in the camera frame (PhotometricResult::pose_covariance).
struct TagMeasurement {
  size_t layout_index = 0;  // into the layout
  TagPose pose;
  Matrix6d covariance = Matrix6d::Identity();
  // The perturbation's change with a rolling shutter's shear
  // (PhotometricResult::shear_sensitivity); zero for a corner pose.
  Eigen::Matrix<double, 6, 2> shear_sensitivity =
      Eigen::Matrix<double, 6, 2>::Zero();
};

struct BundleFit {
  bool ok = false;
  TagPose pose;  // the bundle frame in the camera frame
  // Of (omega, dt): omega in the bundle frame, dt in the camera frame.
  Matrix6d covariance = Matrix6d::Identity();
  // Per measurement: its squared Mahalanobis residual at the fit.
  std::vector<double> chi2;
  // The fused perturbation's change with the shear, from the tags' (the
  // fit's normal equations differentiated).
  Eigen::Matrix<double, 6, 2> shear_sensitivity =
      Eigen::Matrix<double, 6, 2>::Zero();
};

// The bundle pose that best explains the tags' measured poses: Gauss-Newton
// on the bundle pose, each tag's residual (measured vs bundle composed with
// layout) weighted by its inverse covariance. With Gaussian per-tag errors
// this is the joint maximum a posteriori pose (flat prior) at first order,
// and the inverse information is its covariance.
BundleFit fuse_bundle(const std::vector<BundleTagLayout>& layout,
                      const std::vector<TagMeasurement>& measurements,
                      int iterations = 5);

struct RobustBundleFit {
  BundleFit fit;             // its covariance times covariance_scale
  std::vector<size_t> kept;  // indices into the measurements
  long dropped = 0;
  // The kept tags' reduced chi-square (6 (n - 1) dof) when above 1, else 1.
  double covariance_scale = 1;
};

// fuse_bundle, dropping the worst tag while its chi-square (6 dof) exceeds
// chi2_gate and more than one tag is left; the chi-squares are first divided
// by the frame's median over its expected 5.35 when that ratio exceeds 1
// (optimistic covariances). The fused covariance is then scaled by the kept
// tags' reduced chi-square when above 1.
RobustBundleFit fuse_bundle_robust(
    const std::vector<BundleTagLayout>& layout,
    const std::vector<TagMeasurement>& measurements, double chi2_gate);

// The bundle rotation implied by a tag's rotation in the camera frame.
Eigen::Matrix3d implied_bundle_rotation(const BundleTagLayout& tag,
                                        const Eigen::Matrix3d& tag_rotation);

// Among every tag's candidate rotations (planar solutions), the implied
// bundle rotation the others agree with best: the least sum, over the other
// tags, of the angle to their nearest candidate. candidates[k] belongs to
// layout[tags[k]].
Eigen::Matrix3d consensus_bundle_rotation(
    const std::vector<BundleTagLayout>& layout, const std::vector<size_t>& tags,
    const std::vector<std::vector<Eigen::Matrix3d>>& candidates);

}  // namespace pushlab
