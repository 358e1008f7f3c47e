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

// What solve_candidates's refinements did: run, of them ended outside
// their start's neighbourhood (the candidate keeps its corner pose), and of
// those stopped after their first round.
struct RefinementCounts {
  long run = 0, left_start = 0, stopped = 0;
  RefinementCounts& operator+=(const RefinementCounts& other) {
    run += other.run, left_start += other.left_start, stopped += other.stopped;
    return *this;
  }
};

// The neighbourhood of its start within which a refinement is used: 0.1
// rad and a fifth of the tag's size.
StartNeighbourhood refinement_neighbourhood(double size_m);

// The planar solutions `poses` of one tag as candidates: the first (or all,
// with refine_all) refined on the tag pattern when a refiner is given, on
// max_pixels when given (PhotometricRefiner::refine); counted into counts
// when given.
std::vector<Candidate> solve_candidates(
    const CameraModel& camera, const cv::Mat1b& image,
    const std::vector<TagPose>& poses, bool refine_all,
    const std::array<cv::Point2d, 4>& corners, double size_m,
    const PhotometricRefiner* refiner, std::optional<int> max_pixels = {},
    RefinementCounts* counts = nullptr,
    const Eigen::Vector2d& shear = Eigen::Vector2d::Zero());

// Index of the candidate to keep, given the previous kept rotation.
size_t choose_candidate(const std::vector<Candidate>& candidates,
                        const Eigen::Matrix3d* previous);

}  // namespace pushlab
