#include "pushlab/track/photometric_refinement.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>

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

inline void tag_plane_point(const double* homography, double ray_x,
                            double ray_y, double* xc, double* yc) {
  const double* h = homography;
  const double inv = 1 / (h[6] * ray_x + h[7] * ray_y + h[8]);
  *xc = (h[0] * ray_x + h[1] * ray_y + h[2]) * inv;
  *yc = (h[3] * ray_x + h[4] * ray_y + h[5]) * inv;
}

int clamp_cell(int index, int count) { return std::clamp(index, 0, count - 1); }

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
uint32_t pixel_key(int column, int row) {
  uint64_t h =
      (static_cast<uint64_t>(row) << 32) ^ static_cast<uint32_t>(column);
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

// The value alone.
inline double template_value_only(const NormalCdfTable& cdf,
                                  const PixelData& pixel, double xc, double yc,
                                  const double* sigma) {
  const double inv_x = 1 / sigma[0], inv_y = 1 / sigma[1];
  double px[4], py[4];
  for (int k = 0; k < 4; ++k) {
    px[k] = normal_cdf(cdf, (xc - (pixel.ci - 1 + k)) * inv_x);
    py[k] = normal_cdf(cdf, (yc - (pixel.cj - 1 + k)) * inv_y);
  }
  double value = 0;
  for (int b = 0; b < 3; ++b) {
    double g = 0;
    for (int a = 0; a < 3; ++a) {
      if (pixel.white & (1u << (3 * b + a))) g += px[a] - px[a + 1];
    }
    value += (py[b] - py[b + 1]) * g;
  }
  return value;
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

// Every pixel of one frame in one cost function with analytic Jacobians
// (per-pixel residual blocks with autodiff cost ~30x more). Robustness by
// iteratively reweighted least squares: fixed per-pixel weights.
class PixelsCost : public ceres::CostFunction {
 public:
  static constexpr int kParameters = 13;  // omega, dt, photo, sigma x y

  PixelsCost(const FrameContext& context, const std::vector<PixelData>& pixels,
             const std::vector<double>& weights)
      : c_(context),
        pixels_(pixels),
        weights_(weights),
        cdf_(normal_cdf_table()) {
    set_num_residuals(static_cast<int>(pixels.size()));
    *mutable_parameter_block_sizes() = {3, 3, 5, 2};
  }

  // Keep the unweighted residuals and Jacobian rows of the latest
  // evaluation with Jacobians: Ceres ends at a point it linearised, so the
  // final reweighting and the covariance need no evaluation of their own.
  void record_linearization() {
    residuals_.resize(pixels_.size());
    rows_.resize(kParameters * pixels_.size());
  }
  // The recorded residuals and rows if they were evaluated at parameters.
  bool linearized_at(double const* const* parameters) const {
    if (!recorded_) return false;
    const double* at = at_.data();
    for (int block = 0; block < 4; ++block) {
      for (int k = 0; k < parameter_block_sizes()[block]; ++k) {
        if (parameters[block][k] != *at++) return false;
      }
    }
    return true;
  }
  const std::vector<double>& residuals() const { return residuals_; }
  const std::vector<double>& rows() const { return rows_; }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    if (jacobians == nullptr) {
      evaluate_residuals(parameters, residuals);
    } else {
      evaluate_linearization(parameters, residuals, jacobians);
    }
    return true;
  }

 private:
  void evaluate_residuals(double const* const* parameters,
                          double* residuals) const {
    const double* photo = parameters[2];
    const double* sigma = parameters[3];
    const double scale = c_.cell_m / c_.half_size;
    double r[9], t[3], h[9];
    frame_pose(c_, parameters[0], parameters[1], r, t);
    plane_homography(c_, r, t, h);
    for (size_t i = 0; i < pixels_.size(); ++i) {
      const PixelData& px = pixels_[i];
      double xc, yc;
      tag_plane_point(h, px.u, px.v, &xc, &yc);
      const double value = template_value_only(cdf_, px, xc, yc, sigma);
      const double xn = (xc - c_.half_n) * scale;
      const double yn = (yc - c_.half_n) * scale;
      const double gain = photo[1] + photo[2] * xn + photo[3] * yn;
      residuals[i] = std::sqrt(weights_[i]) *
                     (px.observed - photo[0] - gain * tone(value, photo[4]));
    }
  }

  // The plane homography and its derivatives in (omega, dt), once per call.
  HomographyJet homography_jet(double const* const* parameters) const {
    using Jet = ceres::Jet<double, 6>;
    Jet omega[3], dt[3], rj[9], tj[3], hj[9];
    for (int k = 0; k < 3; ++k) {
      omega[k] = Jet(parameters[0][k], k);
      dt[k] = Jet(parameters[1][k], 3 + k);
    }
    frame_pose(c_, omega, dt, rj, tj);
    plane_homography(c_, rj, tj, hj);
    HomographyJet homography;
    for (int m = 0; m < 9; ++m) {
      homography.h[m] = hj[m].a;
      for (int k = 0; k < 6; ++k) homography.hd[m][k] = hj[m].v[k];
    }
    return homography;
  }

  // The unweighted residual of one pixel and its gradient in all parameters.
  double pixel_linearization(const PixelData& px, const double* photo,
                             const double* sigma,
                             const HomographyJet& homography,
                             double* gradient) const {
    const double* h = homography.h;
    const auto& hd = homography.hd;
    double* g = gradient;
    const double scale = c_.cell_m / c_.half_size;
    const double u = px.u, v = px.v;
    const double inv = 1 / (h[6] * u + h[7] * v + h[8]);
    const double xc = (h[0] * u + h[1] * v + h[2]) * inv;
    const double yc = (h[3] * u + h[4] * v + h[5]) * inv;
    const TemplateValue t = template_value(cdf_, px, xc, yc, sigma);
    const double xn = (xc - c_.half_n) * scale;
    const double yn = (yc - c_.half_n) * scale;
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
    g[6] = -1, g[7] = -tv, g[8] = -xn * tv, g[9] = -yn * tv;
    g[10] = -gain * t.value * (1 - t.value);
    g[11] = -gain * dv * t.d_sigma_x;
    g[12] = -gain * dv * t.d_sigma_y;
    return residual;
  }

  void evaluate_linearization(double const* const* parameters,
                              double* residuals, double** jacobians) const {
    const double* photo = parameters[2];
    const double* sigma = parameters[3];
    const HomographyJet homography = homography_jet(parameters);
    const bool record = !rows_.empty();
    for (size_t i = 0; i < pixels_.size(); ++i) {
      double g[kParameters];
      const double residual =
          pixel_linearization(pixels_[i], photo, sigma, homography, g);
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
        for (int k = 0; k < 5; ++k) jacobians[2][5 * i + k] = sw * g[6 + k];
      }
      if (jacobians[3] != nullptr) {
        jacobians[3][2 * i] = sw * g[11];
        jacobians[3][2 * i + 1] = sw * g[12];
      }
    }
    if (record) {
      double* at = at_.data();
      for (int block = 0; block < 4; ++block) {
        for (int k = 0; k < parameter_block_sizes()[block]; ++k) {
          *at++ = parameters[block][k];
        }
      }
      recorded_ = true;
    }
  }

  const FrameContext& c_;
  const std::vector<PixelData>& pixels_;
  const std::vector<double>& weights_;
  const NormalCdfTable& cdf_;
  // Ceres evaluates one problem on one thread (num_threads = 1).
  mutable std::vector<double> residuals_, rows_;
  mutable std::array<double, kParameters> at_{};
  mutable bool recorded_ = false;
};

// Unweighted residual of one pixel at the pose whose plane homography is
// given.
double pixel_residual(const FrameContext& context, const NormalCdfTable& cdf,
                      const PixelData& pixel, const double* homography,
                      const double* photo, const double* sigma) {
  double xc, yc;
  tag_plane_point(homography, pixel.u, pixel.v, &xc, &yc);
  const double value = template_value_only(cdf, pixel, xc, yc, sigma);
  const double scale = context.cell_m / context.half_size;
  const double xn = (xc - context.half_n) * scale,
               yn = (yc - context.half_n) * scale;
  return pixel.observed - photo[0] -
         (photo[1] + photo[2] * xn + photo[3] * yn) * tone(value, photo[4]);
}

FrameContext make_frame_context(const TagPose& init, const TagTemplate& tag,
                                double size_m) {
  FrameContext context;
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) context.r0[3 * a + b] = init.rotation(a, b);
    context.t0[a] = init.translation(a);
  }
  context.cell_m = tag.cell_size(size_m);
  context.half_n = 0.5 * tag.total_width;
  context.half_size = 0.5 * size_m;
  context.tag = &tag;
  return context;
}

// Inclusive pixel bounds, clipped to the image.
struct PixelBox {
  int x0, y0, x1, y1;
};

// Image bounding box of the whole template under the initial pose.
PixelBox template_box(const CameraModel& camera, const TagPose& init,
                      const FrameContext& context) {
  const double hw = context.half_n * context.cell_m;
  const std::vector<cv::Point2d> outline = project_tag_points(
      camera, init, {{-hw, -hw, 0}, {hw, -hw, 0}, {hw, hw, 0}, {-hw, hw, 0}});
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (const cv::Point2d& p : outline) {
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  }
  PixelBox box;
  box.x0 = std::max(0, static_cast<int>(std::floor(x0)));
  box.y0 = std::max(0, static_cast<int>(std::floor(y0)));
  box.x1 = std::min(camera.width - 1, static_cast<int>(std::ceil(x1)));
  box.y1 = std::min(camera.height - 1, static_cast<int>(std::ceil(y1)));
  return box;
}

// Per cell, once: the white 3x3 neighbours, the neighbours of the other
// value and whether any is undefined.
struct CellInfo {
  uint16_t white = 0, other = 0;
  bool undefined = false;
};

std::vector<CellInfo> cell_neighbourhoods(const TagTemplate& tag) {
  const int n = tag.total_width;
  std::vector<CellInfo> cells(static_cast<size_t>(n) * n);
  for (int cj = 0; cj < n; ++cj) {
    for (int ci = 0; ci < n; ++ci) {
      CellInfo& info = cells[static_cast<size_t>(cj) * n + ci];
      const short here = tag.cells(cj, ci);
      for (int b = -1; b <= 1; ++b) {
        for (int a = -1; a <= 1; ++a) {
          const short other =
              tag.cells(clamp_cell(cj + b, n), clamp_cell(ci + a, n));
          const int bit = 3 * (b + 1) + (a + 1);
          if (other > 0) info.white |= static_cast<uint16_t>(1u << bit);
          if (other < 0) info.undefined = true;
          if (other != here) info.other |= static_cast<uint16_t>(1u << bit);
        }
      }
    }
  }
  return cells;
}

// Whether the point (xc, yc) of cell (ci, cj) is within sqrt(band2) cells
// of a neighbour of the other value.
bool near_edge(const CellInfo& info, double xc, double yc, int ci, int cj,
               double band2) {
  bool near = false;
  for (uint16_t bits = info.other; bits != 0 && !near; bits &= bits - 1) {
    const int bit = __builtin_ctz(bits);
    const int a = bit % 3 - 1, b = bit / 3 - 1;
    // Distance from the pixel to the neighbour cell, in cells.
    const double dx = a < 0 ? xc - ci : a > 0 ? ci + 1 - xc : 0;
    const double dy = b < 0 ? yc - cj : b > 0 ? cj + 1 - yc : 0;
    near = dx * dx + dy * dy < band2;
  }
  return near;
}

// A big tag is scanned on a coarser pixel grid, leaving at least 1.3x the
// pixels kept (edge bands cover ~2 band_px / cell_px of the tag).
int scan_stride(const PhotometricOptions& options, const PixelBox& box,
                double cell_px) {
  if (options.max_pixels <= 0) return 1;
  const double area =
      static_cast<double>(box.x1 - box.x0 + 1) * (box.y1 - box.y0 + 1);
  const double edge_fraction = std::min(1.0, 2 * options.band_px / cell_px);
  return std::max(1, static_cast<int>(std::sqrt(area * edge_fraction /
                                                (1.3 * options.max_pixels))));
}

// The pixels near an edge between cells of different value, and grey-level
// histograms of the cell interiors (for their medians).
struct EdgeSamples {
  std::vector<PixelData> pixels;
  std::array<int, 256> black{}, white{};
  int black_count = 0, white_count = 0;
};

// The parts of one refinement that do not change during the solve.
struct ScanInput {
  const cv::Mat1b& image;
  const std::vector<cv::Vec2d>& rays;  // of every pixel, row-major
  const TagTemplate& tag;
  const FrameContext& context;
};

EdgeSamples scan_edges(const ScanInput& input, const PixelBox& box, double band,
                       int stride) {
  const int n = input.tag.total_width;
  const int width = input.image.cols;
  const double zero3[3] = {0, 0, 0};
  double r_init[9], t_init[3], h_init[9];
  frame_pose(input.context, zero3, zero3, r_init, t_init);
  plane_homography(input.context, r_init, t_init, h_init);
  const double band2 = band * band;
  const std::vector<CellInfo> cells = cell_neighbourhoods(input.tag);
  EdgeSamples samples;
  // The grid is anchored to the image, not to the tag's bounding box.
  const int gx0 = (box.x0 + stride - 1) / stride * stride;
  const int gy0 = (box.y0 + stride - 1) / stride * stride;
  for (int y = gy0; y <= box.y1; y += stride) {
    for (int x = gx0; x <= box.x1; x += stride) {
      const cv::Vec2d& ray = input.rays[static_cast<size_t>(y) * width + x];
      double xc, yc;
      tag_plane_point(h_init, ray[0], ray[1], &xc, &yc);
      if (!(xc > 0.3 && yc > 0.3 && xc < n - 0.3 && yc < n - 0.3)) continue;
      const int ci = static_cast<int>(xc), cj = static_cast<int>(yc);
      const CellInfo& info = cells[static_cast<size_t>(cj) * n + ci];
      if (info.undefined) continue;
      const uint8_t g = input.image(y, x);
      if (!near_edge(info, xc, yc, ci, cj, band2)) {
        if (input.tag.cells(cj, ci) > 0) {
          ++samples.white[g], ++samples.white_count;
        } else {
          ++samples.black[g], ++samples.black_count;
        }
        continue;
      }
      samples.pixels.push_back({ray[0], ray[1], static_cast<double>(g), ci, cj,
                                pixel_key(x, y), info.white});
    }
  }
  return samples;
}

// A big tag has far more edge pixels than the pose needs: a random (by
// position) subsample keeps the cost flat whatever the resolution.
void subsample(std::vector<PixelData>& pixels, int max_pixels) {
  if (max_pixels <= 0 || pixels.size() <= static_cast<size_t>(max_pixels)) {
    return;
  }
  const double keep = static_cast<double>(max_pixels) / pixels.size();
  const auto limit = static_cast<uint32_t>(keep * 4294967295.0);
  std::vector<PixelData> kept;
  kept.reserve(static_cast<size_t>(max_pixels * 1.1));
  for (const PixelData& p : pixels) {
    if (p.key <= limit) kept.push_back(p);
  }
  pixels.swap(kept);
}

// The value of rank count / 2, as nth_element would pick it.
double histogram_median(const std::array<int, 256>& histogram, int count) {
  int seen = 0;
  for (int g = 0; g < 256; ++g) {
    seen += histogram[g];
    if (seen > count / 2) return static_cast<double>(g);
  }
  return 255.0;
}

double median(std::vector<double>& values) {
  std::nth_element(values.begin(), values.begin() + values.size() / 2,
                   values.end());
  return values[values.size() / 2];
}

constexpr size_t kMinPixels = 200;

// The first IRLS round uses the pixels whose key has these two bits zero.
bool in_coarse_quarter(const PixelData& pixel) {
  return (pixel.key >> 30) == 0;
}

// The Ceres solves of one refinement: the pose, photometric and blur
// parameters, and the Cauchy weights re-estimated between solves (IRLS).
class IrlsSolve {
 public:
  IrlsSolve(const FrameContext& context, const std::vector<PixelData>& pixels,
            const PhotometricOptions& options, double cell_px,
            double black_level, double white_level)
      : context_(context),
        pixels_(pixels),
        options_(options),
        cell_px_(cell_px),
        photo_{black_level, white_level - black_level, 0, 0, 0},
        sigma_{options.initial_blur_px / cell_px,
               options.initial_blur_px / cell_px},
        weights_(pixels.size(), 1.0),
        abs_residuals_(pixels.size()),
        s2_(options.loss_scale * options.loss_scale),
        problem_(problem_options()),
        cost_(context, pixels, weights_) {
    cost_.record_linearization();
    add_pixels(problem_, cost_);
  }
  IrlsSolve(const IrlsSolve&) = delete;
  IrlsSolve& operator=(const IrlsSolve&) = delete;

  // False when a solve ends without a usable solution.
  bool solve();
  // Covariance of the pose perturbation (omega, dt): the model-based one
  // (residual variance times H^-1, times the model-error factor squared)
  // and how much larger the line-clustered sandwich is. None when the
  // information matrix is singular.
  struct PoseCovariance {
    Eigen::Matrix<double, 6, 6> model;
    double inflation = 1;
  };
  std::optional<PoseCovariance> pose_covariance(double residual_sd2);
  Eigen::MatrixXd clustered_score_covariance(
      const Eigen::Map<const Eigen::Matrix<
          double, Eigen::Dynamic, PixelsCost::kParameters, Eigen::RowMajor>>&
          jacobian) const;
  // Robust (MAD) scatter of the residuals; reorders them.
  double residual_sd() { return 1.4826 * median(abs_residuals_); }

  const double* omega() const { return omega_; }
  const double* dt() const { return dt_; }
  double sigma() const { return std::sqrt(sigma_[0] * sigma_[1]); }
  double sigma_x() const { return sigma_[0]; }
  double sigma_y() const { return sigma_[1]; }
  double robust_cost() const { return robust_cost_; }
  int iterations() const {
    return static_cast<int>(summary_.iterations.size());
  }

 private:
  static ceres::Problem::Options problem_options() {
    ceres::Problem::Options options;
    options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    return options;
  }
  ceres::Solver::Options solver_options() const;
  void add_pixels(ceres::Problem& problem, PixelsCost& cost);
  void reweight(size_t index, double residual);
  void update(bool coarse_only);
  bool solve_coarse(const ceres::Solver::Options& solver_options);

  const FrameContext& context_;
  const std::vector<PixelData>& pixels_;
  const PhotometricOptions& options_;
  const double cell_px_;
  double omega_[3] = {0, 0, 0}, dt_[3] = {0, 0, 0};
  double photo_[5];
  double sigma_[2];
  std::vector<double> weights_;
  std::vector<double> abs_residuals_;
  double robust_cost_ = 0;
  const double s2_;
  ceres::Problem problem_;
  PixelsCost cost_;  // every pixel, in problem_
  ceres::Solver::Summary summary_;
};

void IrlsSolve::add_pixels(ceres::Problem& problem, PixelsCost& cost) {
  problem.AddResidualBlock(&cost, nullptr, omega_, dt_, photo_, sigma_);
  for (int k = 0; k < 2; ++k) {
    problem.SetParameterLowerBound(sigma_, k, 0.05 / cell_px_);
    problem.SetParameterUpperBound(sigma_, k, 3.0 / cell_px_);
  }
  // |c| <= 1 keeps the tone curve monotonic.
  problem.SetParameterLowerBound(photo_, 4, -1);
  problem.SetParameterUpperBound(photo_, 4, 1);
}

ceres::Solver::Options IrlsSolve::solver_options() const {
  ceres::Solver::Options options;
  // 13 parameters: the normal equations are tiny; QR on the N x 11
  // Jacobian cost more than the residuals.
  options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  options.max_num_iterations = options_.max_iterations;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  // Gauss-Newton converges in 2-4 steps; a step changing the cost by less
  // than 1e-4 of it is ~0.1 standard error of the pose for 500 pixels.
  options.function_tolerance = 1e-4;
  options.parameter_tolerance = 1e-8;
  // The bound on the blur alone makes the problem constrained; the steps
  // already land inside it, so the projected line search is skipped.
  options.max_num_line_search_step_size_iterations = 0;
  return options;
}

void IrlsSolve::reweight(size_t index, double residual) {
  abs_residuals_[index] = std::abs(residual);
  weights_[index] = 1 / (1 + residual * residual / s2_);
  robust_cost_ += 0.5 * s2_ * std::log1p(residual * residual / s2_);
}

// The weights at the current parameters, of every pixel or of those in the
// coarse subset only.
void IrlsSolve::update(bool coarse_only) {
  robust_cost_ = 0;
  double rm[9], tv[3], h[9];
  frame_pose(context_, omega_, dt_, rm, tv);
  plane_homography(context_, rm, tv, h);
  const NormalCdfTable& cdf = normal_cdf_table();
  for (size_t i = 0; i < pixels_.size(); ++i) {
    if (coarse_only && !in_coarse_quarter(pixels_[i])) continue;
    reweight(i, pixel_residual(context_, cdf, pixels_[i], h, photo_, sigma_));
  }
}

// The first round, from the corner pose, only has to bring the pose near
// the minimum: a quarter of the pixels do that at a quarter of the cost.
bool IrlsSolve::solve_coarse(const ceres::Solver::Options& solver_options) {
  std::vector<PixelData> coarse;
  std::vector<double> coarse_weights;
  for (size_t i = 0; i < pixels_.size(); ++i) {
    if (!in_coarse_quarter(pixels_[i])) continue;
    coarse.push_back(pixels_[i]);
    coarse_weights.push_back(weights_[i]);
  }
  ceres::Problem coarse_problem(problem_options());
  PixelsCost coarse_cost(context_, coarse, coarse_weights);
  add_pixels(coarse_problem, coarse_cost);
  ceres::Solve(solver_options, &coarse_problem, &summary_);
  if (!summary_.IsSolutionUsable()) return false;
  update(false);
  return true;
}

bool IrlsSolve::solve() {
  ceres::Solver::Options options = solver_options();
  const bool coarse =
      options_.irls_rounds > 1 && pixels_.size() >= 4 * kMinPixels &&
      std::any_of(pixels_.begin(), pixels_.end(), in_coarse_quarter);
  update(coarse);
  int round = 0;
  if (coarse) {
    if (!solve_coarse(options)) return false;
    round = 1;
  }
  const double* params[4] = {omega_, dt_, photo_, sigma_};
  for (; round < options_.irls_rounds; ++round) {
    // Later rounds only re-weight: they start at the solution.
    if (round > 0)
      options.max_num_iterations = options_.max_reweighted_iterations;
    ceres::Solve(options, &problem_, &summary_);
    if (!summary_.IsSolutionUsable()) return false;
    if (cost_.linearized_at(params)) {
      robust_cost_ = 0;
      for (size_t i = 0; i < pixels_.size(); ++i) {
        reweight(i, cost_.residuals()[i]);
      }
    } else {
      update(false);
    }
  }
  return true;
}

// The residuals of real images are not independent pixel by pixel: a model
// error (an edge a little off in print, a tone or blur the model does not
// have, JPEG blocks, demosaicing) is shared along a cell edge. The score
// (weighted residual times Jacobian row) is summed per edge line of the
// template, the nearer of x = k and y = k, and the lines taken as the
// independent pieces of evidence: the meat of a cluster-robust sandwich.
Eigen::MatrixXd IrlsSolve::clustered_score_covariance(
    const Eigen::Map<const Eigen::Matrix<
        double, Eigen::Dynamic, PixelsCost::kParameters, Eigen::RowMajor>>&
        jacobian) const {
  constexpr int kP = PixelsCost::kParameters;
  constexpr int kLines = 64;  // per direction, more than any family's width
  std::vector<Eigen::Matrix<double, kP, 1>> scores(
      2 * kLines, Eigen::Matrix<double, kP, 1>::Zero());
  std::vector<bool> used(2 * kLines, false);
  double rm[9], tv[3], h[9];
  frame_pose(context_, omega_, dt_, rm, tv);
  plane_homography(context_, rm, tv, h);
  for (size_t i = 0; i < pixels_.size(); ++i) {
    double xc, yc;
    tag_plane_point(h, pixels_[i].u, pixels_[i].v, &xc, &yc);
    const long lx = std::lround(xc), ly = std::lround(yc);
    const int line =
        std::abs(xc - lx) < std::abs(yc - ly)
            ? static_cast<int>(std::clamp(lx, 0L, kLines - 1L))
            : kLines + static_cast<int>(std::clamp(ly, 0L, kLines - 1L));
    scores[line] += weights_[i] * cost_.residuals()[i] *
                    jacobian.row(static_cast<Eigen::Index>(i)).transpose();
    used[line] = true;
  }
  Eigen::MatrixXd meat = Eigen::MatrixXd::Zero(kP, kP);
  int clusters = 0;
  for (int line = 0; line < 2 * kLines; ++line) {
    if (!used[line]) continue;
    meat += scores[line] * scores[line].transpose();
    ++clusters;
  }
  if (clusters > 1) meat *= clusters / (clusters - 1.0);
  return meat;
}

// Covariance of all 13 parameters at the solution, the pose block: the
// model-based s^2 H^-1 (H the weighted information, s the robust residual
// sd) and the line-clustered sandwich H^-1 M H^-1, both times the
// model-error factor squared.
std::optional<IrlsSolve::PoseCovariance> IrlsSolve::pose_covariance(
    double residual_sd2) {
  const double* params[4] = {omega_, dt_, photo_, sigma_};
  if (!cost_.linearized_at(params)) {
    std::vector<double> r(pixels_.size());
    std::vector<double> j0(3 * pixels_.size()), j1(3 * pixels_.size()),
        j2(5 * pixels_.size()), j3(2 * pixels_.size());
    double* jac[4] = {j0.data(), j1.data(), j2.data(), j3.data()};
    if (!cost_.Evaluate(params, r.data(), jac)) return std::nullopt;
  }
  constexpr int kP = PixelsCost::kParameters;
  const auto n_pixels = static_cast<Eigen::Index>(pixels_.size());
  const Eigen::Map<
      const Eigen::Matrix<double, Eigen::Dynamic, kP, Eigen::RowMajor>>
      jacobian(cost_.rows().data(), n_pixels, kP);
  const Eigen::Map<const Eigen::VectorXd> weight(weights_.data(), n_pixels);
  // Dynamic size: Eigen's condition estimate warns at fixed size 13.
  const Eigen::MatrixXd full_information =
      jacobian.transpose() * weight.asDiagonal() * jacobian;
  Eigen::LDLT<Eigen::MatrixXd> ldlt(full_information);
  if (ldlt.info() != Eigen::Success || ldlt.rcond() < 1e-14) {
    return std::nullopt;
  }
  const Eigen::MatrixXd inverse = ldlt.solve(Eigen::MatrixXd::Identity(kP, kP));
  const Eigen::MatrixXd sandwich =
      inverse * clustered_score_covariance(jacobian) * inverse;
  const double k2 = options_.model_error_factor * options_.model_error_factor;
  const double s2 = residual_sd2;
  PoseCovariance out;
  out.model = k2 * s2 * inverse.topLeftCorner<6, 6>();
  // The sandwich's size relative to the model's, averaged over the pose's
  // directions: tr(A^-1 B) / 6.
  const Eigen::Matrix<double, 6, 6> pose_sandwich =
      k2 * sandwich.topLeftCorner<6, 6>();
  Eigen::LDLT<Eigen::Matrix<double, 6, 6>> model_ldlt(out.model);
  if (model_ldlt.info() != Eigen::Success) return std::nullopt;
  out.inflation = model_ldlt.solve(pose_sandwich).trace() / 6;
  if (!(out.inflation > 0) || !std::isfinite(out.inflation)) {
    return std::nullopt;
  }
  return out;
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
  const FrameContext context = make_frame_context(init, tag_, size_m_);
  const double cell_px = camera_.fx() * context.cell_m / init.translation.z();
  if (!(cell_px > 2)) return result;  // too small to say more than corners

  const PixelBox box = template_box(camera_, init, context);
  const double band = options_.band_px / cell_px;  // in cells
  EdgeSamples samples = scan_edges({image, rays_, tag_, context}, box, band,
                                   scan_stride(options_, box, cell_px));
  std::vector<PixelData>& pixels = samples.pixels;
  if (pixels.size() < kMinPixels || samples.black_count < 20 ||
      samples.white_count < 20) {
    return result;
  }
  subsample(pixels, options_.max_pixels);
  const double black_level =
      histogram_median(samples.black, samples.black_count);
  const double white_level =
      histogram_median(samples.white, samples.white_count);
  if (white_level - black_level < 10) return result;  // no contrast

  IrlsSolve solve(context, pixels, options_, cell_px, black_level, white_level);
  if (!solve.solve()) return result;
  const double sd = solve.residual_sd();
  const std::optional<IrlsSolve::PoseCovariance> cov =
      solve.pose_covariance(sd * sd);
  if (!cov) return result;

  const double* omega = solve.omega();
  const double* dt = solve.dt();
  const Eigen::Vector3d w(omega[0], omega[1], omega[2]);
  const Eigen::Matrix3d rw =
      w.norm() > 0
          ? Eigen::AngleAxisd(w.norm(), w / w.norm()).toRotationMatrix()
          : Eigen::Matrix3d::Identity();
  result.pose.rotation = init.rotation * rw;
  result.pose.translation =
      init.translation + Eigen::Vector3d(dt[0], dt[1], dt[2]);
  result.model_covariance = cov->model;
  result.inflation = cov->inflation;
  result.pose_covariance = cov->model * cov->inflation;
  result.residual_sd = sd;
  result.blur_px = solve.sigma() * cell_px;
  result.cost = solve.robust_cost() / pixels.size();
  result.iterations = solve.iterations();
  result.pixels = static_cast<int>(pixels.size());
  result.ok = result.pose.rotation.allFinite() &&
              result.pose.translation.allFinite() &&
              result.pose_covariance.allFinite();
  return result;
}

}  // namespace pushlab
