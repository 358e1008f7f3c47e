#include "pushlab/track/bundle_pose.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "pushlab/track/so3.h"

namespace pushlab {
namespace {

constexpr double kChi2Median6 = 5.348;  // median of chi-square, 6 dof

// Residual (rotation in the tag frame, translation in the camera frame) of
// a measured tag pose against the bundle pose composed with its layout.
Eigen::Matrix<double, 6, 1> residual(const TagPose& bundle,
                                     const BundleTagLayout& tag,
                                     const TagPose& measured) {
  const Eigen::Matrix3d predicted = bundle.rotation * tag.rotation;
  Eigen::Matrix<double, 6, 1> r;
  r.head<3>() = log_rotation(predicted.transpose() * measured.rotation);
  r.tail<3>() = measured.translation -
                (bundle.translation + bundle.rotation * tag.position);
  return r;
}

}  // namespace

std::vector<BundleTagLayout> bundle_layout(const SessionManifest::Tag& tag) {
  if (tag.bundle.empty()) {
    BundleTagLayout one;
    one.id = tag.id;
    one.size_m = tag.size_m;
    return {one};
  }
  std::vector<BundleTagLayout> out;
  for (const SessionManifest::BundleTag& b : tag.bundle) {
    BundleTagLayout layout;
    layout.id = b.id;
    layout.size_m = b.size_m;
    layout.rotation = Eigen::Quaterniond(b.quaternion[0], b.quaternion[1],
                                         b.quaternion[2], b.quaternion[3])
                          .normalized()
                          .toRotationMatrix();
    layout.position =
        Eigen::Vector3d(b.position_m[0], b.position_m[1], b.position_m[2]);
    out.push_back(layout);
  }
  return out;
}

Eigen::Matrix3d implied_bundle_rotation(const BundleTagLayout& tag,
                                        const Eigen::Matrix3d& tag_rotation) {
  return tag_rotation * tag.rotation.transpose();
}

BundleFit fuse_bundle(const std::vector<BundleTagLayout>& layout,
                      const std::vector<TagMeasurement>& measurements,
                      int iterations) {
  BundleFit fit;
  if (measurements.empty()) return fit;
  // Start from the most precise tag's implied bundle pose.
  const TagMeasurement* start = &measurements.front();
  for (const TagMeasurement& m : measurements) {
    if (m.covariance.trace() < start->covariance.trace()) start = &m;
  }
  const BundleTagLayout& first = layout[start->layout_index];
  fit.pose.rotation = implied_bundle_rotation(first, start->pose.rotation);
  fit.pose.translation =
      start->pose.translation - fit.pose.rotation * first.position;
  std::vector<Matrix6d> weights;
  for (const TagMeasurement& m : measurements) {
    weights.push_back(m.covariance.inverse());
  }
  Matrix6d information = Matrix6d::Zero();
  // Sum of J^T W G over the tags at the final pose.
  Eigen::Matrix<double, 6, 2> shear = Eigen::Matrix<double, 6, 2>::Zero();
  for (int it = 0; it <= iterations; ++it) {
    // Perturbing the bundle by R Exp(delta), t + tau: the tag's rotation
    // residual moves by -R_k^T delta, its translation residual by
    // R [p_k]x delta - tau (first order).
    information.setZero();
    Eigen::Matrix<double, 6, 1> gradient = Eigen::Matrix<double, 6, 1>::Zero();
    for (size_t i = 0; i < measurements.size(); ++i) {
      const BundleTagLayout& tag = layout[measurements[i].layout_index];
      Matrix6d j = Matrix6d::Zero();
      j.topLeftCorner<3, 3>() = -tag.rotation.transpose();
      j.bottomLeftCorner<3, 3>() = fit.pose.rotation * skew(tag.position);
      j.bottomRightCorner<3, 3>() = -Eigen::Matrix3d::Identity();
      const Eigen::Matrix<double, 6, 1> r =
          residual(fit.pose, tag, measurements[i].pose);
      information += j.transpose() * weights[i] * j;
      gradient += j.transpose() * weights[i] * r;
      if (it == iterations) {
        // A tag's perturbation moves its residual by itself (first order).
        shear += j.transpose() * weights[i] * measurements[i].shear_sensitivity;
      }
    }
    if (it == iterations) break;  // the information at the final pose
    const Eigen::Matrix<double, 6, 1> step =
        information.ldlt().solve(-gradient);
    if (!step.allFinite()) return fit;
    fit.pose.rotation = fit.pose.rotation * exp_rotation(step.head<3>());
    fit.pose.translation += step.tail<3>();
    if (step.norm() < 1e-12) iterations = it + 1;
  }
  fit.covariance = information.inverse();
  if (!fit.covariance.allFinite()) return fit;
  // At the fit sum J^T W r = 0; with the residuals moved by G s the fused
  // perturbation moves by -H^-1 sum J^T W G s.
  fit.shear_sensitivity = -fit.covariance * shear;
  for (size_t i = 0; i < measurements.size(); ++i) {
    const Eigen::Matrix<double, 6, 1> r = residual(
        fit.pose, layout[measurements[i].layout_index], measurements[i].pose);
    fit.chi2.push_back(r.dot(weights[i] * r));
  }
  fit.ok = true;
  return fit;
}

RobustBundleFit fuse_bundle_robust(
    const std::vector<BundleTagLayout>& layout,
    const std::vector<TagMeasurement>& measurements, double chi2_gate) {
  RobustBundleFit out;
  std::vector<TagMeasurement> used = measurements;
  for (size_t i = 0; i < measurements.size(); ++i) out.kept.push_back(i);
  while (true) {
    out.fit = fuse_bundle(layout, used);
    if (!out.fit.ok || used.size() < 2) return out;
    // Covariances of real images are optimistic (real_bench: residuals 4x
    // the rotation sd, 18x the position sd), so the chi-square is taken
    // relative to the frame's own median once that exceeds its expected
    // value (5.35 for 6 dof): only a tag far out of line with the others
    // is dropped.
    std::vector<double> sorted = out.fit.chi2;
    std::sort(sorted.begin(), sorted.end());
    const size_t n = sorted.size();
    const double median =
        n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
    const double scale = std::max(1.0, median / kChi2Median6);
    const auto worst =
        std::max_element(out.fit.chi2.begin(), out.fit.chi2.end());
    if (*worst <= chi2_gate * scale) {
      // The kept tags' scatter beyond their covariances (reduced
      // chi-square, 6 (n - 1) dof) widens the fused covariance: tags of one
      // frame share errors the fusion would otherwise average away.
      double total = 0;
      for (double c : out.fit.chi2) total += c;
      out.covariance_scale =
          std::max(1.0, total / (6.0 * static_cast<double>(n - 1)));
      out.fit.covariance *= out.covariance_scale;
      return out;
    }
    const size_t k = static_cast<size_t>(worst - out.fit.chi2.begin());
    used.erase(used.begin() + static_cast<long>(k));
    out.kept.erase(out.kept.begin() + static_cast<long>(k));
    ++out.dropped;
  }
}

Eigen::Matrix3d consensus_bundle_rotation(
    const std::vector<BundleTagLayout>& layout, const std::vector<size_t>& tags,
    const std::vector<std::vector<Eigen::Matrix3d>>& candidates) {
  Eigen::Matrix3d best = Eigen::Matrix3d::Identity();
  double best_score = std::numeric_limits<double>::infinity();
  for (size_t a = 0; a < tags.size(); ++a) {
    for (const Eigen::Matrix3d& ra : candidates[a]) {
      const Eigen::Matrix3d implied =
          implied_bundle_rotation(layout[tags[a]], ra);
      double score = 0;
      for (size_t b = 0; b < tags.size(); ++b) {
        if (b == a || candidates[b].empty()) continue;
        double nearest = std::numeric_limits<double>::infinity();
        for (const Eigen::Matrix3d& rb : candidates[b]) {
          nearest = std::min(nearest,
                             rotation_angle(implied, implied_bundle_rotation(
                                                         layout[tags[b]], rb)));
        }
        score += nearest;
      }
      if (score < best_score) best_score = score, best = implied;
    }
  }
  return best;
}

}  // namespace pushlab
