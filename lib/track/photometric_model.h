#pragma once

// The image model of the photometric refinement (photometric_refinement.h):
// the blurred tag template seen through the tag plane's homography, under a
// photometric model, for every edge pixel of one frame. Internal to the
// track stage.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "pushlab/track/normal_cdf.h"
#include "pushlab/track/tag_family.h"

namespace pushlab {

// What every pixel residual of one frame shares.
struct FrameContext {
  double r0[9];  // the start pose's rotation, row-major
  double t0[3];
  double cell_m;     // cell edge, metres
  double half_n;     // total_width / 2
  double half_size;  // tag size / 2 (normalises the gain gradient)
  const TagTemplate* tag;
};

// The parameters: the pose R0 Exp(omega), t0 + dt; the photometric model
// (offset, gain, gain gradient in x and y, tone curve c); the edge blur
// sigma across x and y edges, in cells.
constexpr int kPhotometricParameters = 13;
using PhotometricParameters = std::array<double, kPhotometricParameters>;
constexpr int kOmega = 0, kDt = 3, kPhoto = 6, kSigma = 11;

// The plane homography of the pose (omega, dt) relative to the context's.
void pose_homography(const FrameContext& context, const double* omega,
                     const double* dt, double* homography);

inline void tag_plane_point(const double* homography, double ray_x,
                            double ray_y, double* xc, double* yc) {
  const double* h = homography;
  const double inv = 1 / (h[6] * ray_x + h[7] * ray_y + h[8]);
  *xc = (h[0] * ray_x + h[1] * ray_y + h[2]) * inv;
  *yc = (h[3] * ray_x + h[4] * ray_y + h[5]) * inv;
}

struct PixelData {
  double u, v, observed;  // normalised ray, grey level
  int ci, cj;             // template cell under the pose it was found at
  uint32_t key;           // hash of the pixel position, for subsampling
  uint16_t white;         // bit 3 b + a: cell (cj - 1 + b, ci - 1 + a) white
};

// The residuals (observed less modelled grey level) and their gradients in
// all 13 parameters of a set of pixels at one parameter point, and the
// weighted normal equations built from them.
class PixelModel {
 public:
  PixelModel(const FrameContext& context, const std::vector<PixelData>& pixels);

  // Residuals and gradient rows at x (rows() is N x 13, row-major).
  void evaluate(const PhotometricParameters& x);

  struct NormalEquations {
    Eigen::Matrix<double, kPhotometricParameters, kPhotometricParameters>
        information;                                            // J^T W J
    Eigen::Matrix<double, kPhotometricParameters, 1> gradient;  // J^T W r
    double cost = 0;                                            // r^T W r / 2
  };
  // From the latest evaluate(); weights per pixel.
  NormalEquations normal_equations(const std::vector<double>& weights) const;

  // d residual / d (ray_x, ray_y) of every pixel at x: how the residual
  // changes when the pixel's ray moves in the image (a rolling shutter
  // shifts each row by its capture time times the tag's image velocity).
  std::vector<Eigen::Vector2d> ray_gradients(
      const PhotometricParameters& x) const;

  const std::vector<double>& residuals() const { return residuals_; }
  const std::vector<double>& rows() const { return rows_; }
  // Keeps the latest evaluation aside (before trying a step) and brings it
  // back (when the step is rejected).
  void save() {
    saved_residuals_.swap(residuals_);
    saved_rows_.swap(rows_);
    residuals_.resize(saved_residuals_.size());
    rows_.resize(saved_rows_.size());
  }
  void restore() {
    saved_residuals_.swap(residuals_);
    saved_rows_.swap(rows_);
  }

 private:
  const FrameContext& context_;
  const std::vector<PixelData>& pixels_;
  const NormalCdfTable& cdf_;
  std::vector<double> residuals_, rows_;
  std::vector<double> saved_residuals_, saved_rows_;
};

}  // namespace pushlab
