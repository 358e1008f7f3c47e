#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "pushlab/io/camera_model.h"
#include "pushlab/track/photometric_scan.h"
#include "pushlab/track/rolling_shutter.h"
#include "pushlab/track/tag_family.h"
#include "pushlab/track/tag_pose.h"

namespace pushlab {

struct PhotometricOptions {
  int max_iterations = 10;            // first IRLS round
  int max_reweighted_iterations = 4;  // each later round
  int irls_rounds = 2;
  double loss_scale = 15;        // grey levels; Cauchy: fingers over the tag
  double initial_blur_px = 0.8;  // Gaussian edge spread, also estimated
  double band_px = 2.5;          // pixels this close to a cell edge are used
  int max_pixels = 2000;         // even subsample beyond this; 0: all
  // The pose's errors are mostly model error that varies slowly with the
  // view, which the residuals of one frame under-report: the line-clustered
  // sandwich covariance times this factor is what the errors are. 2 brings
  // the z-scores to sd ~1 on rendered sessions (against truth) and on the
  // real board sequence (rigidity), README "Precision on real images".
  double model_error_factor = 2.0;
  // ... measured with this many pixels. Part of the error is fixed by the
  // view, and more pixels do not average it down: with n pixels the factor
  // squared is model_error_factor^2 (n / model_error_pixels)^(1/4), the
  // ratio held within [0.5, 1], where it was measured (docs/methods.md
  // section 9, "Its covariance"). 0: the same whatever n.
  double model_error_pixels = 2000;
  // A refinement given a StartNeighbourhood stops after its first (coarse)
  // round when that round already ends outside it (README "Speed of
  // extract": at 640x480 half the refinements were of a planar solution
  // that walked off to the other's minimum, to be discarded). False: every
  // refinement runs to the end (no pose of the bench and test sessions
  // differs; a test compares the two).
  bool stop_outside_start = true;
};

// The poses a refinement may end at and still be about the tag pose it
// started from; one further away has locked onto something else (an
// occluding finger, the other planar solution's minimum), and callers
// discard it.
struct StartNeighbourhood {
  double rotation_rad = 0;  // R0^T R's angle
  double translation_m = 0;
  bool contains(const TagPose& start, const TagPose& pose) const;
};

struct PhotometricResult {
  // False when there is nothing to fit (an image not of the camera's size,
  // cells under 2 px, too few edge or interior pixels or no black/white
  // contrast under the start pose, as for a start a cell or more off the
  // tag) or the solve, the covariance or the result is not usable. True does
  // not vouch for a start several degrees off, which can stop short of the
  // minimum: callers compare the pose with the corner pose.
  bool ok = false;
  TagPose pose;  // reproj_px left to the caller (corners vs detection)
  // Covariance of the pose perturbation (omega, dt): the rotation
  // R Exp(omega) in the tag frame (rad), the translation t + dt in the
  // camera frame (m). model_covariance is the residual variance times the
  // inverse information (pixels independent), times model_error_factor^2;
  // inflation is how much larger the line-clustered sandwich is (edge
  // errors shared along a line), a noisy per-frame figure;
  // pose_covariance = inflation x model_covariance.
  Eigen::Matrix<double, 6, 6> model_covariance =
      Eigen::Matrix<double, 6, 6>::Identity();
  double inflation = 1;
  Eigen::Matrix<double, 6, 6> pose_covariance =
      Eigen::Matrix<double, 6, 6>::Identity();
  Eigen::Matrix3d rotation_covariance() const {
    return pose_covariance.topLeftCorner<3, 3>();
  }
  // With a rolling shutter (camera line_delay_s != 0), what moves the pose
  // perturbation (omega, dt) to the time the row through the principal
  // point is read for a true shear s (the image shift per pixel row:
  // normalised image units per row, the tag's image velocity times the
  // line delay), first order in s: shear.change(s). sensitivity is the
  // change with a shear about the principal row; applied the shear the
  // refinement modelled (about the tag's centre row), and offset the
  // change the rows between that and the principal row add. Zero without a
  // line delay.
  ShearCorrection shear;
  double residual_sd = 0;  // robust (MAD) residual scatter, grey levels
  double blur_px = 0;
  double cost = 0;  // final robust cost per pixel
  int pixels = 0;
  int iterations = 0;  // of the last IRLS round
  // Not ok for it: the first round already ended outside the start's
  // neighbourhood, and the later ones were not run.
  bool stopped_outside_start = false;
};

// Direct photometric alignment of the known tag image: the 6-DoF pose, a
// photometric model (offset, gain, linear gain gradient, a tone curve) and
// the edge blur across x and y edges are fitted (Levenberg-Marquardt) to the
// pixels around every cell edge, each pixel's distortion-corrected ray
// intersected with the tag plane. Thread-safe (const); the per-pixel rays are
// computed once.
class PhotometricRefiner {
 public:
  PhotometricRefiner(const CameraModel& camera, TagTemplate tag, double size_m,
                     const PhotometricOptions& options = {});

  // max_pixels, when given, is this frame's budget instead of the options'.
  // With a neighbourhood of init, a first round ending clearly outside it
  // stops the refinement there (stop_outside_start): the later rounds
  // move the pose by far less than the margin this leaves.
  // With shear (and a camera line delay) the image is modelled as sheared
  // by it about the tag's centre row (PhotometricResult::shear).
  PhotometricResult refine(const cv::Mat1b& image, const TagPose& init,
                           std::optional<int> max_pixels = {},
                           const StartNeighbourhood* neighbourhood = nullptr,
                           const Eigen::Vector2d* shear = nullptr) const;

 private:
  CameraModel camera_;
  TagTemplate tag_;
  double size_m_;
  PhotometricOptions options_;
  RayTable rays_;
  std::vector<CellInfo> cells_;  // of tag_
};

}  // namespace pushlab
