#include "pushlab/track/tag_candidates.h"

#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "pushlab/track/rolling_shutter.h"

namespace pushlab {

Eigen::Matrix<double, 6, 6> corner_covariance(const CameraModel& camera,
                                              const TagPose& pose,
                                              double size_m, double sigma_px) {
  const double s = size_m / 2;
  const std::vector<cv::Point3d> object{
      {-s, s, 0}, {s, s, 0}, {s, -s, 0}, {-s, -s, 0}};
  const Eigen::AngleAxisd aa(pose.rotation);
  const Eigen::Vector3d v = aa.axis() * aa.angle();
  cv::Mat jacobian;
  std::vector<cv::Point2d> projected;
  cv::projectPoints(object, cv::Vec3d(v.x(), v.y(), v.z()),
                    cv::Vec3d(pose.translation.x(), pose.translation.y(),
                              pose.translation.z()),
                    camera.camera_matrix, camera.distortion, projected,
                    jacobian);
  Eigen::MatrixXd j;
  cv::cv2eigen(jacobian.colRange(0, 6), j);
  const Eigen::Matrix<double, 6, 6> info = j.transpose() * j;
  const Eigen::Matrix<double, 6, 6> cov =
      info.completeOrthogonalDecomposition().pseudoInverse() * sigma_px *
      sigma_px;
  // OpenCV's rvec perturbation is (to first order) in the camera frame;
  // the tag-frame one is R^T of it.
  Eigen::Matrix<double, 6, 6> to_tag = Eigen::Matrix<double, 6, 6>::Identity();
  to_tag.topLeftCorner<3, 3>() = pose.rotation.transpose();
  return to_tag * cov * to_tag.transpose();
}

double corner_rms(const CameraModel& camera, const TagPose& pose,
                  const std::array<cv::Point2d, 4>& corners, double size_m) {
  const double s = size_m / 2;
  const std::vector<cv::Point2d> p = project_tag_points(
      camera, pose, {{-s, s, 0}, {s, s, 0}, {s, -s, 0}, {-s, -s, 0}});
  double sum = 0;
  for (int c = 0; c < 4; ++c) {
    const cv::Point2d d = p[c] - corners[c];
    sum += d.dot(d);
  }
  return std::sqrt(sum / 4);
}

Candidate refined_candidate(const PhotometricResult& refined) {
  Candidate c;
  c.pose = refined.pose;
  c.covariance = refined.pose_covariance;
  c.model_covariance = refined.model_covariance;
  c.inflation = refined.inflation;
  c.shear = refined.shear;
  c.cost = refined.cost;
  c.refined = true;
  return c;
}

StartNeighbourhood refinement_neighbourhood(double size_m) {
  return {0.1, 0.2 * size_m};
}

std::vector<Candidate> solve_candidates(
    const CameraModel& camera, const cv::Mat1b& image,
    const std::vector<TagPose>& poses, bool refine_all,
    const std::array<cv::Point2d, 4>& corners, double size_m,
    const PhotometricRefiner* refiner, std::optional<int> max_pixels,
    RefinementCounts* counts, const Eigen::Vector2d& shear) {
  const double size = size_m;
  const StartNeighbourhood near = refinement_neighbourhood(size);
  RefinementCounts counted;
  std::vector<Candidate> candidates;
  for (size_t i = 0; i < poses.size(); ++i) {
    const TagPose& pose = poses[i];
    Candidate c;
    c.pose = pose;
    if (refiner != nullptr && (i == 0 || refine_all)) {
      const PhotometricResult r =
          refiner->refine(image, pose, max_pixels, &near, &shear);
      ++counted.run;
      // A refinement that wanders far from the corners has locked onto
      // something else (an occluding finger, the other planar solution's
      // minimum); keep the corner pose then.
      // A modelled shear moves the pose away from the corners' (fitted to
      // the sheared image) by up to degrees: the neighbourhood is of the
      // pose the model without it would have given, to first order.
      TagPose unsheared = r.pose;
      if (!r.shear.applied.isZero()) {
        move_to_principal_row(unsheared.rotation, unsheared.translation,
                              r.shear.change(Eigen::Vector2d::Zero()),
                              Eigen::Vector3d::Zero());
      }
      if (r.stopped_outside_start) {
        ++counted.left_start, ++counted.stopped;
      } else if (r.ok && !near.contains(pose, unsheared)) {
        ++counted.left_start;
      } else if (r.ok) {
        c = refined_candidate(r);
      }
    }
    if (!c.refined) c.covariance = corner_covariance(camera, pose, size, 0.15);
    c.pose.reproj_px = corner_rms(camera, c.pose, corners, size);
    candidates.push_back(c);
  }
  if (counts != nullptr) *counts += counted;
  return candidates;
}

size_t choose_candidate(const std::vector<Candidate>& candidates,
                        const Eigen::Matrix3d* previous) {
  const std::vector<Candidate>& c = candidates;
  if (c.size() < 2) return 0;
  if (c[0].refined && !c[1].refined) return 0;  // continuity chose already
  const bool refined = c[0].refined && c[1].refined;
  if (refined && rotation_angle(c[0].pose.rotation, c[1].pose.rotation) <
                     1.0 * M_PI / 180) {
    return c[1].cost < c[0].cost ? 1 : 0;  // both ended in one minimum
  }
  if (refined &&
      std::abs(c[0].cost - c[1].cost) > 0.02 * std::min(c[0].cost, c[1].cost)) {
    return c[1].cost < c[0].cost ? 1 : 0;  // the pattern decides
  }
  if (previous != nullptr) {
    return rotation_angle(c[1].pose.rotation, *previous) <
                   rotation_angle(c[0].pose.rotation, *previous)
               ? 1
               : 0;
  }
  return 0;  // best corner reprojection
}

}  // namespace pushlab
