#include "pushlab/track/photometric_refinement.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "pushlab/track/normal_cdf.h"

namespace pushlab {
namespace {

// What every pixel residual of one frame shares.
struct FrameContext {
  double r0[9];  // initial rotation, row-major
  double t0[3];
  double cell_m;     // cell edge, metres
  double half_n;     // total_width / 2
  double half_size;  // tag size / 2 (normalises the gain gradient)
  const TagTemplate* tag;
};

// The pose R0 Exp(omega), t0 + dt (rotation row-major).
template <typename T>
void frame_pose(const FrameContext& c, const T* omega, const T* dt, T* r,
                T* t) {
  T w[9];
  ceres::AngleAxisToRotationMatrix(omega, ceres::RowMajorAdapter3x3(w));
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      r[3 * a + b] = c.r0[3 * a] * w[b] + c.r0[3 * a + 1] * w[3 + b] +
                     c.r0[3 * a + 2] * w[6 + b];
    }
    t[a] = c.t0[a] + dt[a];
  }
}

// The tag plane (normal R e3 through t) seen from the camera is a
// homography of the normalised ray (u, v, 1): the tag-plane point in cells,
// origin at the template's corner, is (h0 . ray, h1 . ray) / (h2 . ray).
// Built once per pose, it replaces a ray-plane intersection per pixel.
template <typename T>
void plane_homography(const FrameContext& c, const T* r, const T* t, T* h) {
  const T n[3] = {r[2], r[5], r[8]};
  const T nt = n[0] * t[0] + n[1] * t[1] + n[2] * t[2];
  for (int row = 0; row < 2; ++row) {
    const T axis[3] = {r[row], r[3 + row], r[6 + row]};
    const T a = axis[0] * t[0] + axis[1] * t[1] + axis[2] * t[2];
    for (int m = 0; m < 3; ++m) {
      h[3 * row + m] = (nt * axis[m] - a * n[m]) / c.cell_m + c.half_n * n[m];
    }
  }
  for (int m = 0; m < 3; ++m) h[6 + m] = n[m];
}

inline void tag_plane_point(const double* h, double u, double v, double* xc,
                            double* yc) {
  const double inv = 1 / (h[6] * u + h[7] * v + h[8]);
  *xc = (h[0] * u + h[1] * v + h[2]) * inv;
  *yc = (h[3] * u + h[4] * v + h[5]) * inv;
}

int clamp_cell(int k, int n) { return std::clamp(k, 0, n - 1); }

struct PixelData {
  double u, v, observed;  // normalised ray, grey level
  int ci, cj;             // template cell under the initial pose
  uint32_t key;           // hash of the pixel position, for subsampling
  uint16_t white;         // bit 3 b + a: cell (cj - 1 + b, ci - 1 + a) white
};

// Subsamples must depend on which pixels they are, not on how many came
// before: an index-based subsample of a set that gained one pixel is a
// different subsample, and the pose moved by its sampling noise (~0.05 deg)
// between two corner estimates 2e-5 px apart.
uint32_t pixel_key(int x, int y) {
  uint64_t h = (static_cast<uint64_t>(y) << 32) ^ static_cast<uint32_t>(x);
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdULL;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ULL;
  h ^= h >> 33;
  return static_cast<uint32_t>(h);
}

// The blurred template at (xc, yc) in cells: value and its derivatives in
// xc, yc and the blur sigma. The 3x3 cells around the pixel's initial cell
// are enough because the blur is a small fraction of a cell.
struct TemplateValue {
  double value, d_x, d_y, d_sigma;
};

inline TemplateValue template_value(const NormalCdfTable& cdf,
                                    const PixelData& p, double xc, double yc,
                                    double sigma) {
  const double inv = 1 / sigma;
  double px[4], dpx[4], spx[4], py[4], dpy[4], spy[4];
  for (int k = 0; k < 4; ++k) {
    const double zx = (xc - (p.ci - 1 + k)) * inv;
    const double zy = (yc - (p.cj - 1 + k)) * inv;
    double gx, gy;
    px[k] = normal_cdf(cdf, zx, &gx), dpx[k] = gx * inv,
    spx[k] = -gx * zx * inv;
    py[k] = normal_cdf(cdf, zy, &gy), dpy[k] = gy * inv,
    spy[k] = -gy * zy * inv;
  }
  TemplateValue t{0, 0, 0, 0};
  for (int b = 0; b < 3; ++b) {
    double g = 0, dg = 0, sg = 0;  // sum over the row of white cells
    for (int a = 0; a < 3; ++a) {
      if (p.white & (1u << (3 * b + a))) {
        g += px[a] - px[a + 1];
        dg += dpx[a] - dpx[a + 1];
        sg += spx[a] - spx[a + 1];
      }
    }
    const double fy = py[b] - py[b + 1];
    t.value += fy * g;
    t.d_x += fy * dg;
    t.d_y += (dpy[b] - dpy[b + 1]) * g;
    t.d_sigma += (spy[b] - spy[b + 1]) * g + fy * sg;
  }
  return t;
}

// The value alone.
inline double template_value_only(const NormalCdfTable& cdf, const PixelData& p,
                                  double xc, double yc, double sigma) {
  const double inv = 1 / sigma;
  double px[4], py[4];
  for (int k = 0; k < 4; ++k) {
    px[k] = normal_cdf(cdf, (xc - (p.ci - 1 + k)) * inv);
    py[k] = normal_cdf(cdf, (yc - (p.cj - 1 + k)) * inv);
  }
  double value = 0;
  for (int b = 0; b < 3; ++b) {
    double g = 0;
    for (int a = 0; a < 3; ++a) {
      if (p.white & (1u << (3 * b + a))) g += px[a] - px[a + 1];
    }
    value += (py[b] - py[b + 1]) * g;
  }
  return value;
}

// Every pixel of one frame in one cost function with analytic Jacobians
// (per-pixel residual blocks with autodiff cost ~30x more). Robustness by
// iteratively reweighted least squares: fixed per-pixel weights.
class PixelsCost : public ceres::CostFunction {
 public:
  static constexpr int kParameters = 11;  // omega, dt, photo, sigma

  PixelsCost(const FrameContext& c, const std::vector<PixelData>& pixels,
             const std::vector<double>& weights)
      : c_(c), pixels_(pixels), weights_(weights), cdf_(normal_cdf_table()) {
    set_num_residuals(static_cast<int>(pixels.size()));
    *mutable_parameter_block_sizes() = {3, 3, 4, 1};
  }

  // Keep the unweighted residuals and Jacobian rows of the latest
  // evaluation with Jacobians: Ceres ends at a point it linearised, so the
  // final reweighting and the covariance need no evaluation of their own.
  void record_linearization() {
    residuals_.resize(pixels_.size());
    rows_.resize(kParameters * pixels_.size());
  }
  // The recorded residuals and rows if they were evaluated at p.
  bool linearized_at(double const* const* p) const {
    if (!recorded_) return false;
    const double* at = at_.data();
    for (int block = 0; block < 4; ++block) {
      for (int k = 0; k < parameter_block_sizes()[block]; ++k) {
        if (p[block][k] != *at++) return false;
      }
    }
    return true;
  }
  const std::vector<double>& residuals() const { return residuals_; }
  const std::vector<double>& rows() const { return rows_; }

  bool Evaluate(double const* const* p, double* residuals,
                double** jacobians) const override {
    const double* photo = p[2];
    const double sigma = p[3][0];
    const double scale = c_.cell_m / c_.half_size;
    if (jacobians == nullptr) {
      double r[9], t[3], h[9];
      frame_pose(c_, p[0], p[1], r, t);
      plane_homography(c_, r, t, h);
      for (size_t i = 0; i < pixels_.size(); ++i) {
        const PixelData& px = pixels_[i];
        double xc, yc;
        tag_plane_point(h, px.u, px.v, &xc, &yc);
        const double value = template_value_only(cdf_, px, xc, yc, sigma);
        const double xn = (xc - c_.half_n) * scale;
        const double yn = (yc - c_.half_n) * scale;
        const double gain = photo[1] + photo[2] * xn + photo[3] * yn;
        residuals[i] =
            std::sqrt(weights_[i]) * (px.observed - photo[0] - gain * value);
      }
      return true;
    }
    // The homography and its derivatives in (omega, dt), once per call.
    using Jet = ceres::Jet<double, 6>;
    Jet omega[3], dt[3], rj[9], tj[3], hj[9];
    for (int k = 0; k < 3; ++k) {
      omega[k] = Jet(p[0][k], k);
      dt[k] = Jet(p[1][k], 3 + k);
    }
    frame_pose(c_, omega, dt, rj, tj);
    plane_homography(c_, rj, tj, hj);
    double h[9], hd[9][6];
    for (int m = 0; m < 9; ++m) {
      h[m] = hj[m].a;
      for (int k = 0; k < 6; ++k) hd[m][k] = hj[m].v[k];
    }
    const bool record = !rows_.empty();
    for (size_t i = 0; i < pixels_.size(); ++i) {
      const PixelData& px = pixels_[i];
      const double u = px.u, v = px.v;
      const double inv = 1 / (h[6] * u + h[7] * v + h[8]);
      const double xc = (h[0] * u + h[1] * v + h[2]) * inv;
      const double yc = (h[3] * u + h[4] * v + h[5]) * inv;
      const TemplateValue t = template_value(cdf_, px, xc, yc, sigma);
      const double xn = (xc - c_.half_n) * scale;
      const double yn = (yc - c_.half_n) * scale;
      const double gain = photo[1] + photo[2] * xn + photo[3] * yn;
      const double residual = px.observed - photo[0] - gain * t.value;
      const double dr_dx = -(gain * t.d_x + photo[2] * scale * t.value);
      const double dr_dy = -(gain * t.d_y + photo[3] * scale * t.value);
      // d(xc)/dp = (dq0 - xc dq2) / q2, likewise yc: the chain rule through
      // the homography's rows with weights a, b, e.
      const double a = dr_dx * inv, b = dr_dy * inv, e = -(a * xc + b * yc);
      double g[kParameters];
      for (int k = 0; k < 6; ++k) {
        g[k] = a * (hd[0][k] * u + hd[1][k] * v + hd[2][k]) +
               b * (hd[3][k] * u + hd[4][k] * v + hd[5][k]) +
               e * (hd[6][k] * u + hd[7][k] * v + hd[8][k]);
      }
      g[6] = -1, g[7] = -t.value, g[8] = -xn * t.value, g[9] = -yn * t.value;
      g[10] = -gain * t.d_sigma;
      if (record) {
        residuals_[i] = residual;
        std::copy(g, g + kParameters, rows_.data() + kParameters * i);
      }
      const double sw = std::sqrt(weights_[i]);
      residuals[i] = sw * residual;
      if (jacobians[0] != nullptr) {
        for (int k = 0; k < 3; ++k) jacobians[0][3 * i + k] = sw * g[k];
      }
      if (jacobians[1] != nullptr) {
        for (int k = 0; k < 3; ++k) jacobians[1][3 * i + k] = sw * g[3 + k];
      }
      if (jacobians[2] != nullptr) {
        for (int k = 0; k < 4; ++k) jacobians[2][4 * i + k] = sw * g[6 + k];
      }
      if (jacobians[3] != nullptr) jacobians[3][i] = sw * g[10];
    }
    if (record) {
      double* at = at_.data();
      for (int block = 0; block < 4; ++block) {
        for (int k = 0; k < parameter_block_sizes()[block]; ++k) {
          *at++ = p[block][k];
        }
      }
      recorded_ = true;
    }
    return true;
  }

 private:
  const FrameContext& c_;
  const std::vector<PixelData>& pixels_;
  const std::vector<double>& weights_;
  const NormalCdfTable& cdf_;
  // Ceres evaluates one problem on one thread (num_threads = 1).
  mutable std::vector<double> residuals_, rows_;
  mutable std::array<double, kParameters> at_{};
  mutable bool recorded_ = false;
};

// Unweighted residual of one pixel, h the pose's plane homography.
double pixel_residual(const FrameContext& c, const NormalCdfTable& cdf,
                      const PixelData& px, const double* h, const double* photo,
                      double sigma) {
  double xc, yc;
  tag_plane_point(h, px.u, px.v, &xc, &yc);
  const double value = template_value_only(cdf, px, xc, yc, sigma);
  const double scale = c.cell_m / c.half_size;
  const double xn = (xc - c.half_n) * scale, yn = (yc - c.half_n) * scale;
  return px.observed - photo[0] -
         (photo[1] + photo[2] * xn + photo[3] * yn) * value;
}

}  // namespace

PhotometricRefiner::PhotometricRefiner(const CameraModel& camera,
                                       TagTemplate tag, double size_m,
                                       const PhotometricOptions& options)
    : camera_(camera),
      tag_(std::move(tag)),
      size_m_(size_m),
      options_(options) {
  std::vector<cv::Point2d> pixels;
  pixels.reserve(static_cast<size_t>(camera.width) * camera.height);
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) pixels.emplace_back(x, y);
  }
  const std::vector<cv::Point2d> normalised = undistort_points(camera, pixels);
  rays_.resize(normalised.size());
  for (size_t i = 0; i < normalised.size(); ++i) {
    rays_[i] = cv::Vec2d(normalised[i].x, normalised[i].y);
  }
}

PhotometricResult PhotometricRefiner::refine(const cv::Mat1b& image,
                                             const TagPose& init) const {
  PhotometricResult result;
  if (image.cols != camera_.width || image.rows != camera_.height) {
    return result;
  }
  FrameContext c;
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) c.r0[3 * a + b] = init.rotation(a, b);
    c.t0[a] = init.translation(a);
  }
  c.cell_m = tag_.cell_size(size_m_);
  c.half_n = 0.5 * tag_.total_width;
  c.half_size = 0.5 * size_m_;
  c.tag = &tag_;
  const int n = tag_.total_width;
  const double cell_px = camera_.fx() * c.cell_m / init.translation.z();
  if (!(cell_px > 2)) return result;  // too small to say more than corners

  // Image bounding box of the whole template under the initial pose.
  const double hw = c.half_n * c.cell_m;
  const std::vector<cv::Point2d> outline = project_tag_points(
      camera_, init, {{-hw, -hw, 0}, {hw, -hw, 0}, {hw, hw, 0}, {-hw, hw, 0}});
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (const cv::Point2d& p : outline) {
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  }
  const int ix0 = std::max(0, static_cast<int>(std::floor(x0)));
  const int iy0 = std::max(0, static_cast<int>(std::floor(y0)));
  const int ix1 = std::min(camera_.width - 1, static_cast<int>(std::ceil(x1)));
  const int iy1 = std::min(camera_.height - 1, static_cast<int>(std::ceil(y1)));

  // Pixels near an edge between cells of different value.
  const double zero3[3] = {0, 0, 0};
  double r_init[9], t_init[3], h_init[9];
  frame_pose(c, zero3, zero3, r_init, t_init);
  plane_homography(c, r_init, t_init, h_init);
  const double band = options_.band_px / cell_px;  // in cells
  const double band2 = band * band;
  // Per cell, once: the white 3x3 neighbours, the neighbours of the other
  // value and whether any is undefined.
  struct CellInfo {
    uint16_t white = 0, other = 0;
    bool undefined = false;
  };
  std::vector<CellInfo> cells(static_cast<size_t>(n) * n);
  for (int cj = 0; cj < n; ++cj) {
    for (int ci = 0; ci < n; ++ci) {
      CellInfo& info = cells[static_cast<size_t>(cj) * n + ci];
      const short here = tag_.cells(cj, ci);
      for (int b = -1; b <= 1; ++b) {
        for (int a = -1; a <= 1; ++a) {
          const short other =
              tag_.cells(clamp_cell(cj + b, n), clamp_cell(ci + a, n));
          const int bit = 3 * (b + 1) + (a + 1);
          if (other > 0) info.white |= static_cast<uint16_t>(1u << bit);
          if (other < 0) info.undefined = true;
          if (other != here) info.other |= static_cast<uint16_t>(1u << bit);
        }
      }
    }
  }
  std::vector<PixelData> pixels;
  // Grey-level histograms of the cell interiors, for their medians.
  std::array<int, 256> black{}, white{};
  int black_count = 0, white_count = 0;
  // A big tag is scanned on a coarser pixel grid, leaving at least 1.3x the
  // pixels kept (edge bands cover ~2 band_px / cell_px of the tag).
  int stride = 1;
  if (options_.max_pixels > 0) {
    const double area = static_cast<double>(ix1 - ix0 + 1) * (iy1 - iy0 + 1);
    const double edge_fraction = std::min(1.0, 2 * options_.band_px / cell_px);
    stride =
        std::max(1, static_cast<int>(std::sqrt(area * edge_fraction /
                                               (1.3 * options_.max_pixels))));
  }
  // The grid is anchored to the image, not to the tag's bounding box.
  const int gx0 = (ix0 + stride - 1) / stride * stride;
  const int gy0 = (iy0 + stride - 1) / stride * stride;
  for (int y = gy0; y <= iy1; y += stride) {
    for (int x = gx0; x <= ix1; x += stride) {
      const cv::Vec2d& ray = rays_[static_cast<size_t>(y) * camera_.width + x];
      double xc, yc;
      tag_plane_point(h_init, ray[0], ray[1], &xc, &yc);
      if (!(xc > 0.3 && yc > 0.3 && xc < n - 0.3 && yc < n - 0.3)) continue;
      const int ci = static_cast<int>(xc), cj = static_cast<int>(yc);
      const CellInfo& info = cells[static_cast<size_t>(cj) * n + ci];
      if (info.undefined) continue;
      bool near_edge = false;
      for (uint16_t bits = info.other; bits != 0 && !near_edge;
           bits &= bits - 1) {
        const int bit = __builtin_ctz(bits);
        const int a = bit % 3 - 1, b = bit / 3 - 1;
        // Distance from the pixel to the neighbour cell, in cells.
        const double dx = a < 0 ? xc - ci : a > 0 ? ci + 1 - xc : 0;
        const double dy = b < 0 ? yc - cj : b > 0 ? cj + 1 - yc : 0;
        near_edge = dx * dx + dy * dy < band2;
      }
      const uint8_t g = image(y, x);
      if (!near_edge) {
        if (tag_.cells(cj, ci) > 0) {
          ++white[g], ++white_count;
        } else {
          ++black[g], ++black_count;
        }
        continue;
      }
      pixels.push_back({ray[0], ray[1], static_cast<double>(g), ci, cj,
                        pixel_key(x, y), info.white});
    }
  }
  constexpr size_t kMinPixels = 200;
  if (pixels.size() < kMinPixels || black_count < 20 || white_count < 20) {
    return result;
  }
  // A big tag has far more edge pixels than the pose needs: a random (by
  // position) subsample keeps the cost flat whatever the resolution.
  if (options_.max_pixels > 0 &&
      pixels.size() > static_cast<size_t>(options_.max_pixels)) {
    const double keep =
        static_cast<double>(options_.max_pixels) / pixels.size();
    const auto limit = static_cast<uint32_t>(keep * 4294967295.0);
    std::vector<PixelData> kept;
    kept.reserve(static_cast<size_t>(options_.max_pixels * 1.1));
    for (const PixelData& p : pixels) {
      if (p.key <= limit) kept.push_back(p);
    }
    pixels.swap(kept);
  }
  // The value of rank count / 2, as nth_element would pick it.
  auto histogram_median = [](const std::array<int, 256>& h, int count) {
    int seen = 0;
    for (int g = 0; g < 256; ++g) {
      seen += h[g];
      if (seen > count / 2) return static_cast<double>(g);
    }
    return 255.0;
  };
  auto median = [](std::vector<double>& v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  const double black_level = histogram_median(black, black_count);
  const double white_level = histogram_median(white, white_count);
  if (white_level - black_level < 10) return result;  // no contrast

  double omega[3] = {0, 0, 0}, dt[3] = {0, 0, 0};
  double photo[4] = {black_level, white_level - black_level, 0, 0};
  double sigma[1] = {options_.initial_blur_px / cell_px};

  // Cauchy weights, re-estimated between solves (IRLS).
  std::vector<double> weights(pixels.size(), 1.0);
  std::vector<double> abs_residuals(pixels.size());
  double robust_cost = 0;
  const double s2 = options_.loss_scale * options_.loss_scale;
  auto reweight = [&](size_t i, double r) {
    abs_residuals[i] = std::abs(r);
    weights[i] = 1 / (1 + r * r / s2);
    robust_cost += 0.5 * s2 * std::log1p(r * r / s2);
  };
  // The weights at the current parameters, of every pixel or of those in
  // the coarse subset only.
  auto update = [&](bool coarse_only) {
    robust_cost = 0;
    double rm[9], tv[3], h[9];
    frame_pose(c, omega, dt, rm, tv);
    plane_homography(c, rm, tv, h);
    const NormalCdfTable& cdf = normal_cdf_table();
    for (size_t i = 0; i < pixels.size(); ++i) {
      if (coarse_only && (pixels[i].key >> 30) != 0) continue;
      reweight(i, pixel_residual(c, cdf, pixels[i], h, photo, sigma[0]));
    }
  };
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  PixelsCost cost(c, pixels, weights);
  cost.record_linearization();
  problem.AddResidualBlock(&cost, nullptr, omega, dt, photo, sigma);
  problem.SetParameterLowerBound(sigma, 0, 0.05 / cell_px);
  problem.SetParameterUpperBound(sigma, 0, 3.0 / cell_px);
  const double* params[4] = {omega, dt, photo, sigma};

  ceres::Solver::Options solver_options;
  // 11 parameters: the normal equations are tiny; QR on the N x 11
  // Jacobian cost more than the residuals.
  solver_options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  solver_options.max_num_iterations = options_.max_iterations;
  solver_options.num_threads = 1;
  solver_options.logging_type = ceres::SILENT;
  // Gauss-Newton converges in 2-4 steps; a step changing the cost by less
  // than 1e-4 of it is ~0.1 standard error of the pose for 500 pixels
  // (its square over the pixel count), and Ceres then keeps the point
  // before it. 1e-7 only added a step per round (poses within 0.003 deg).
  solver_options.function_tolerance = 1e-4;
  solver_options.parameter_tolerance = 1e-8;
  // The bound on the blur alone makes the problem constrained, and Ceres
  // then runs a projected line search after every step that evaluates the
  // Jacobian once more; the steps already land inside (Plus projects them
  // onto the bounds) and the results were the same at half the cost.
  solver_options.max_num_line_search_step_size_iterations = 0;
  ceres::Solver::Summary summary;
  // The first round, from the corner pose, only has to bring the pose near
  // the minimum: a quarter of the pixels do that at a quarter of the cost.
  std::vector<PixelData> coarse;
  if (options_.irls_rounds > 1 && pixels.size() >= 4 * kMinPixels) {
    for (const PixelData& p : pixels) {
      if ((p.key >> 30) == 0) coarse.push_back(p);  // a quarter
    }
  }
  update(!coarse.empty());
  int round = 0;
  if (!coarse.empty()) {
    std::vector<double> coarse_weights;
    for (size_t i = 0; i < pixels.size(); ++i) {
      if ((pixels[i].key >> 30) == 0) coarse_weights.push_back(weights[i]);
    }
    ceres::Problem coarse_problem(problem_options);
    PixelsCost coarse_cost(c, coarse, coarse_weights);
    coarse_problem.AddResidualBlock(&coarse_cost, nullptr, omega, dt, photo,
                                    sigma);
    coarse_problem.SetParameterLowerBound(sigma, 0, 0.05 / cell_px);
    coarse_problem.SetParameterUpperBound(sigma, 0, 3.0 / cell_px);
    ceres::Solve(solver_options, &coarse_problem, &summary);
    if (!summary.IsSolutionUsable()) return result;
    update(false);
    round = 1;
  }
  for (; round < options_.irls_rounds; ++round) {
    // Later rounds only re-weight: they start at the solution.
    if (round > 0) {
      solver_options.max_num_iterations = options_.max_reweighted_iterations;
    }
    ceres::Solve(solver_options, &problem, &summary);
    if (!summary.IsSolutionUsable()) return result;
    if (cost.linearized_at(params)) {
      robust_cost = 0;
      for (size_t i = 0; i < pixels.size(); ++i) {
        reweight(i, cost.residuals()[i]);
      }
    } else {
      update(false);
    }
  }
  const double sd = 1.4826 * median(abs_residuals);

  // Covariance of all 11 parameters from the weighted Jacobian at the
  // solution; the rotation block, scaled by the residual variance.
  if (!cost.linearized_at(params)) {
    std::vector<double> r(pixels.size());
    std::vector<double> j0(3 * pixels.size()), j1(3 * pixels.size()),
        j2(4 * pixels.size()), j3(pixels.size());
    double* jac[4] = {j0.data(), j1.data(), j2.data(), j3.data()};
    if (!cost.Evaluate(params, r.data(), jac)) return result;
  }
  constexpr int kP = PixelsCost::kParameters;
  const auto n_pixels = static_cast<Eigen::Index>(pixels.size());
  const Eigen::Map<
      const Eigen::Matrix<double, Eigen::Dynamic, kP, Eigen::RowMajor>>
      jacobian(cost.rows().data(), n_pixels, kP);
  const Eigen::Map<const Eigen::VectorXd> weight(weights.data(), n_pixels);
  // Dynamic size: Eigen's condition estimate warns at fixed size 11.
  const Eigen::MatrixXd full_information =
      jacobian.transpose() * weight.asDiagonal() * jacobian;
  Eigen::LDLT<Eigen::MatrixXd> ldlt(full_information);
  if (ldlt.info() != Eigen::Success || ldlt.rcond() < 1e-14) return result;
  const Eigen::MatrixXd full = ldlt.solve(Eigen::MatrixXd::Identity(kP, kP));
  const Eigen::Matrix3d cov = full.topLeftCorner<3, 3>();

  const Eigen::Vector3d w(omega[0], omega[1], omega[2]);
  const Eigen::Matrix3d rw =
      w.norm() > 0
          ? Eigen::AngleAxisd(w.norm(), w / w.norm()).toRotationMatrix()
          : Eigen::Matrix3d::Identity();
  result.pose.rotation = init.rotation * rw;
  result.pose.translation =
      init.translation + Eigen::Vector3d(dt[0], dt[1], dt[2]);
  result.rotation_covariance = cov * sd * sd;
  result.residual_sd = sd;
  result.blur_px = sigma[0] * cell_px;
  result.cost = robust_cost / pixels.size();
  result.iterations = static_cast<int>(summary.iterations.size());
  result.pixels = static_cast<int>(pixels.size());
  result.ok = result.pose.rotation.allFinite() &&
              result.pose.translation.allFinite() &&
              result.rotation_covariance.allFinite();
  return result;
}

}  // namespace pushlab
