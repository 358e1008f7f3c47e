#include "pushlab/track/photometric_model.h"

#include <ceres/jet.h>
#include <ceres/rotation.h>

#include <cmath>

namespace pushlab {
namespace {

// The pose R0 Exp(omega), t0 + dt (rotation row-major).
template <typename T>
void frame_pose(const FrameContext& context, const T* omega, const T* dt,
                T* rotation, T* translation) {
  T w[9];
  ceres::AngleAxisToRotationMatrix(omega, ceres::RowMajorAdapter3x3(w));
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      rotation[3 * a + b] = context.r0[3 * a] * w[b] +
                            context.r0[3 * a + 1] * w[3 + b] +
                            context.r0[3 * a + 2] * w[6 + b];
    }
    translation[a] = context.t0[a] + dt[a];
  }
}

// The tag plane (normal R e3 through t) seen from the camera is a
// homography of the normalised ray (u, v, 1): the tag-plane point in cells,
// origin at the template's corner, is (h0 . ray, h1 . ray) / (h2 . ray).
// Built once per pose, it replaces a ray-plane intersection per pixel.
template <typename T>
void plane_homography(const FrameContext& context, const T* rotation,
                      const T* translation, T* homography) {
  const T* r = rotation;
  const T* t = translation;
  const T n[3] = {r[2], r[5], r[8]};
  const T nt = n[0] * t[0] + n[1] * t[1] + n[2] * t[2];
  for (int row = 0; row < 2; ++row) {
    const T axis[3] = {r[row], r[3 + row], r[6 + row]};
    const T a = axis[0] * t[0] + axis[1] * t[1] + axis[2] * t[2];
    for (int m = 0; m < 3; ++m) {
      homography[3 * row + m] =
          (nt * axis[m] - a * n[m]) / context.cell_m + context.half_n * n[m];
    }
  }
  for (int m = 0; m < 3; ++m) homography[6 + m] = n[m];
}

// The blurred template at (xc, yc) in cells: value and its derivatives in
// xc, yc and the blur sigma. The 3x3 cells around the pixel's cell are
// enough because the blur is a small fraction of a cell.
struct TemplateValue {
  double value, d_x, d_y, d_sigma_x, d_sigma_y;
};

// The edge blur is two sigmas, across the template's x and y edges: a
// Gaussian blur of any shape in the tag plane (motion blur is one) spreads
// each edge by its covariance along the edge's normal, and every edge is
// along x or y, so the two diagonal terms are all an edge sees.
inline TemplateValue template_value(const NormalCdfTable& cdf,
                                    const PixelData& pixel, double xc,
                                    double yc, const double* sigma) {
  const double inv_x = 1 / sigma[0], inv_y = 1 / sigma[1];
  double px[4], dpx[4], spx[4], py[4], dpy[4], spy[4];
  for (int k = 0; k < 4; ++k) {
    const double zx = (xc - (pixel.ci - 1 + k)) * inv_x;
    const double zy = (yc - (pixel.cj - 1 + k)) * inv_y;
    double gx, gy;
    px[k] = normal_cdf(cdf, zx, &gx), dpx[k] = gx * inv_x,
    spx[k] = -gx * zx * inv_x;
    py[k] = normal_cdf(cdf, zy, &gy), dpy[k] = gy * inv_y,
    spy[k] = -gy * zy * inv_y;
  }
  TemplateValue t{0, 0, 0, 0, 0};
  for (int b = 0; b < 3; ++b) {
    double g = 0, dg = 0, sg = 0;  // sum over the row of white cells
    for (int a = 0; a < 3; ++a) {
      if (pixel.white & (1u << (3 * b + a))) {
        g += px[a] - px[a + 1];
        dg += dpx[a] - dpx[a + 1];
        sg += spx[a] - spx[a + 1];
      }
    }
    const double fy = py[b] - py[b + 1];
    t.value += fy * g;
    t.d_x += fy * dg;
    t.d_y += (dpy[b] - dpy[b + 1]) * g;
    t.d_sigma_x += fy * sg;
    t.d_sigma_y += (spy[b] - spy[b + 1]) * g;
  }
  return t;
}

// The camera's tone curve bends a blurred edge's profile (gamma, JPEG and
// demosaicing too), which moves where the fit puts the edge: the blurred
// template value v in [0, 1] becomes v + c v (1 - v), c = 0 being linear.
inline double tone(double value, double c) {
  return value + c * value * (1 - value);
}

// A plane homography (row-major) and its derivatives in (omega, dt).
struct HomographyJet {
  double h[9];
  double hd[9][6];
};

HomographyJet homography_jet(const FrameContext& context,
                             const PhotometricParameters& x) {
  using Jet = ceres::Jet<double, 6>;
  Jet omega[3], dt[3], rj[9], tj[3], hj[9];
  for (int k = 0; k < 3; ++k) {
    omega[k] = Jet(x[kOmega + k], k);
    dt[k] = Jet(x[kDt + k], 3 + k);
  }
  frame_pose(context, omega, dt, rj, tj);
  plane_homography(context, rj, tj, hj);
  HomographyJet homography;
  for (int m = 0; m < 9; ++m) {
    homography.h[m] = hj[m].a;
    for (int k = 0; k < 6; ++k) homography.hd[m][k] = hj[m].v[k];
  }
  return homography;
}

// The unweighted residual of one pixel and its gradient in all parameters;
// with ray_gradient, also in the pixel's ray (x, y).
inline double pixel_linearization(const FrameContext& c, const PixelData& px,
                                  const NormalCdfTable& cdf,
                                  const PhotometricParameters& x,
                                  const HomographyJet& homography, double* g,
                                  Eigen::Vector2d* ray_gradient = nullptr) {
  const double* photo = x.data() + kPhoto;
  const double* sigma = x.data() + kSigma;
  const double* h = homography.h;
  const auto& hd = homography.hd;
  const double scale = c.cell_m / c.half_size;
  const double u = px.u, v = px.v;
  const double inv = 1 / (h[6] * u + h[7] * v + h[8]);
  const double xc = (h[0] * u + h[1] * v + h[2]) * inv;
  const double yc = (h[3] * u + h[4] * v + h[5]) * inv;
  const TemplateValue t = template_value(cdf, px, xc, yc, sigma);
  const double xn = (xc - c.half_n) * scale;
  const double yn = (yc - c.half_n) * scale;
  const double gain = photo[1] + photo[2] * xn + photo[3] * yn;
  const double tv = tone(t.value, photo[4]);
  const double dv = 1 + photo[4] * (1 - 2 * t.value);  // dv / d value
  const double residual = px.observed - photo[0] - gain * tv;
  const double dr_dx = -(gain * dv * t.d_x + photo[2] * scale * tv);
  const double dr_dy = -(gain * dv * t.d_y + photo[3] * scale * tv);
  // d(xc)/dp = (dq0 - xc dq2) / q2, likewise yc: the chain rule through
  // the homography's rows with weights a, b, e.
  const double a = dr_dx * inv, b = dr_dy * inv, e = -(a * xc + b * yc);
  for (int k = 0; k < 6; ++k) {
    g[k] = a * (hd[0][k] * u + hd[1][k] * v + hd[2][k]) +
           b * (hd[3][k] * u + hd[4][k] * v + hd[5][k]) +
           e * (hd[6][k] * u + hd[7][k] * v + hd[8][k]);
  }
  if (ray_gradient != nullptr) {
    *ray_gradient = {a * h[0] + b * h[3] + e * h[6],
                     a * h[1] + b * h[4] + e * h[7]};
  }
  g[6] = -1, g[7] = -tv, g[8] = -xn * tv, g[9] = -yn * tv;
  g[10] = -gain * t.value * (1 - t.value);
  g[11] = -gain * dv * t.d_sigma_x;
  g[12] = -gain * dv * t.d_sigma_y;
  return residual;
}

}  // namespace

void pose_homography(const FrameContext& context, const double* omega,
                     const double* dt, double* homography) {
  double r[9], t[3];
  frame_pose(context, omega, dt, r, t);
  plane_homography(context, r, t, homography);
}

PixelModel::PixelModel(const FrameContext& context,
                       const std::vector<PixelData>& pixels)
    : context_(context),
      pixels_(pixels),
      cdf_(normal_cdf_table()),
      residuals_(pixels.size()),
      rows_(kPhotometricParameters * pixels.size()) {}

void PixelModel::evaluate(const PhotometricParameters& x) {
  const HomographyJet homography = homography_jet(context_, x);
  double* row = rows_.data();
  for (size_t i = 0; i < pixels_.size(); ++i) {
    residuals_[i] =
        pixel_linearization(context_, pixels_[i], cdf_, x, homography, row);
    row += kPhotometricParameters;
  }
}

std::vector<Eigen::Vector2d> PixelModel::ray_gradients(
    const PhotometricParameters& x) const {
  const HomographyJet homography = homography_jet(context_, x);
  std::vector<Eigen::Vector2d> out(pixels_.size());
  double row[kPhotometricParameters];
  for (size_t i = 0; i < pixels_.size(); ++i) {
    pixel_linearization(context_, pixels_[i], cdf_, x, homography, row,
                        &out[i]);
  }
  return out;
}

namespace {

constexpr int kP = kPhotometricParameters;

// One R x C block of J^T W J, rows a0.., columns c0..: each entry summed
// over the pixels in their order, as a plain loop over pixels would (the
// same bytes), with the block's sums held in registers across the pixels.
template <int R, int C>
inline void accumulate_block(const double* rows, const double* weights,
                             size_t n, int a0, int c0,
                             double (*h)[kPhotometricParameters]) {
  double acc[R][C] = {};
  const double* row = rows;
  for (size_t i = 0; i < n; ++i, row += kP) {
    const double w = weights[i];
    for (int x = 0; x < R; ++x) {
      const double wa = w * row[a0 + x];
      for (int y = 0; y < C; ++y) acc[x][y] += wa * row[c0 + y];
    }
  }
  for (int x = 0; x < R; ++x) {
    for (int y = 0; y < C; ++y) h[a0 + x][c0 + y] = acc[x][y];
  }
}

// The lower triangle of J^T W J (in 4 x 4 blocks: the diagonal ones whole),
// J^T W r and r^T W r / 2. Eigen's products at this size went through its
// GEMM kernels and cost more than the residuals; a pixel-by-pixel update of
// the whole triangle kept it in memory, not registers.
__attribute__((target_clones("avx2", "default"))) void accumulate_normal(
    const double* rows, const double* residuals, const double* weights,
    size_t n, double (*h)[kPhotometricParameters], double* b, double* cost) {
  static_assert(kPhotometricParameters == 13, "blocks of 4 rows, then 1");
  for (int a0 = 0; a0 < 12; a0 += 4) {
    for (int c0 = 0; c0 <= a0; c0 += 4) {
      accumulate_block<4, 4>(rows, weights, n, a0, c0, h);
    }
  }
  for (int c0 = 0; c0 < 12; c0 += 4) {
    accumulate_block<1, 4>(rows, weights, n, 12, c0, h);
  }
  accumulate_block<1, 1>(rows, weights, n, 12, 12, h);
  const double* row = rows;
  double bs[kP] = {};
  double c = 0;
  for (size_t i = 0; i < n; ++i, row += kP) {
    const double w = weights[i];
    const double r = residuals[i];
    for (int a = 0; a < kP; ++a) bs[a] += w * row[a] * r;
    c += 0.5 * w * r * r;
  }
  for (int a = 0; a < kP; ++a) b[a] = bs[a];
  *cost = c;
}

}  // namespace

PixelModel::NormalEquations PixelModel::normal_equations(
    const std::vector<double>& weights) const {
  double h[kP][kP] = {};
  double b[kP] = {};
  double cost = 0;
  accumulate_normal(rows_.data(), residuals_.data(), weights.data(),
                    pixels_.size(), h, b, &cost);
  NormalEquations ne;
  for (int a = 0; a < kP; ++a) {
    for (int c = 0; c <= a; ++c) {
      ne.information(a, c) = ne.information(c, a) = h[a][c];
    }
    ne.gradient(a) = b[a];
  }
  ne.cost = cost;
  return ne;
}

}  // namespace pushlab
