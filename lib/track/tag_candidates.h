#pragma once

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "pushlab/io/camera_model.h"
#include "pushlab/track/photometric_refinement.h"
#include "pushlab/track/tracker_token.h"

namespace pushlab {

// Corner-only precision: first-order propagation of sigma_px corner noise
// through the projection, rotation block expressed in the tag frame.
Eigen::Matrix<double, 6, 6> corner_covariance(const CameraModel& camera,
                                              const TagPose& pose,
                                              double size_m, double sigma_px);

// RMS distance of the pose's projected corners from the detected ones (px).
double corner_rms(const CameraModel& camera, const TagPose& pose,
                  const std::array<cv::Point2d, 4>& corners, double size_m);

// A refinement's pose and covariances as a candidate.
Candidate refined_candidate(const PhotometricResult& refined);

// The planar solutions `poses` of one tag as candidates: the first (or all,
// with refine_all) refined on the tag pattern when a refiner is given, on
// max_pixels when given (PhotometricRefiner::refine).
std::vector<Candidate> solve_candidates(
    const CameraModel& camera, const cv::Mat1b& image,
    const std::vector<TagPose>& poses, bool refine_all,
    const std::array<cv::Point2d, 4>& corners, double size_m,
    const PhotometricRefiner* refiner, std::optional<int> max_pixels = {});

// Index of the candidate to keep, given the previous kept rotation.
size_t choose_candidate(const std::vector<Candidate>& candidates,
                        const Eigen::Matrix3d* previous);

}  // namespace pushlab
