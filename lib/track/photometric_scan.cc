#include "pushlab/track/photometric_scan.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace pushlab {
namespace {

int clamp_cell(int index, int count) { return std::clamp(index, 0, count - 1); }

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

}  // namespace

RayTable::RayTable(const CameraModel& camera)
    : camera_(camera),
      width_(camera.width),
      height_(camera.height),
      tiles_x_((camera.width + kTile - 1) / kTile),
      tiles_y_((camera.height + kTile - 1) / kTile),
      rays_(static_cast<size_t>(camera.width) * camera.height),
      once_(std::make_unique<std::once_flag[]>(static_cast<size_t>(tiles_x_) *
                                               tiles_y_)) {}

void RayTable::compute_tile(int tx, int ty) const {
  const int x0 = tx * kTile, y0 = ty * kTile;
  const int x1 = std::min(width_, x0 + kTile),
            y1 = std::min(height_, y0 + kTile);
  std::vector<cv::Point2d> pixels;
  pixels.reserve(static_cast<size_t>(kTile) * kTile);
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) pixels.emplace_back(x, y);
  }
  const std::vector<cv::Point2d> normalised = undistort_points(camera_, pixels);
  size_t k = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x, ++k) {
      rays_[static_cast<size_t>(y) * width_ + x] =
          cv::Vec2d(normalised[k].x, normalised[k].y);
    }
  }
}

void RayTable::prepare(const PixelBox& box) const {
  if (box.x0 > box.x1 || box.y0 > box.y1) return;
  for (int ty = box.y0 / kTile; ty <= box.y1 / kTile; ++ty) {
    for (int tx = box.x0 / kTile; tx <= box.x1 / kTile; ++tx) {
      std::call_once(once_[static_cast<size_t>(ty) * tiles_x_ + tx],
                     [&] { compute_tile(tx, ty); });
    }
  }
}

PixelBox template_box(const CameraModel& camera, const FrameContext& context) {
  TagPose pose;
  pose.rotation =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
          context.r0);
  pose.translation =
      Eigen::Vector3d(context.t0[0], context.t0[1], context.t0[2]);
  const double hw = context.half_n * context.cell_m;
  const std::vector<cv::Point2d> outline = project_tag_points(
      camera, pose, {{-hw, -hw, 0}, {hw, -hw, 0}, {hw, hw, 0}, {-hw, hw, 0}});
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (const cv::Point2d& p : outline) {
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  }
  // Within the image; a box wholly outside it is empty (x0 > x1).
  auto clip = [](double value, int last) {
    return static_cast<int>(std::clamp(value, -1.0, last + 1.0));
  };
  PixelBox box;
  box.x0 = std::max(0, clip(std::floor(x0), camera.width - 1));
  box.y0 = std::max(0, clip(std::floor(y0), camera.height - 1));
  box.x1 = std::min(camera.width - 1, clip(std::ceil(x1), camera.width - 1));
  box.y1 = std::min(camera.height - 1, clip(std::ceil(y1), camera.height - 1));
  return box;
}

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

int scan_stride(int max_pixels, double band_px, const PixelBox& box,
                double cell_px) {
  if (max_pixels <= 0) return 1;
  const double area =
      static_cast<double>(box.x1 - box.x0 + 1) * (box.y1 - box.y0 + 1);
  const double edge_fraction = std::min(1.0, 2 * band_px / cell_px);
  return std::max(1, static_cast<int>(
                         std::sqrt(area * edge_fraction / (1.3 * max_pixels))));
}

EdgeSamples scan_edges(const ScanInput& input, const PixelBox& box, double band,
                       int stride) {
  const double zero[3] = {0, 0, 0};
  const TagTemplate& tag = *input.context.tag;
  const int n = tag.total_width;
  double h[9];
  pose_homography(input.context, zero, zero, h);
  const double band2 = band * band;
  EdgeSamples samples;
  // The grid is anchored to the image, not to the tag's bounding box.
  const int gx0 = (box.x0 + stride - 1) / stride * stride;
  const int gy0 = (box.y0 + stride - 1) / stride * stride;
  for (int y = gy0; y <= box.y1; y += stride) {
    const cv::Vec2d* ray_row = input.rays.row(y);
    const uint8_t* image_row = input.image.ptr<uint8_t>(y);
    for (int x = gx0; x <= box.x1; x += stride) {
      const cv::Vec2d& ray = ray_row[x];
      double xc, yc;
      tag_plane_point(h, ray[0], ray[1], &xc, &yc);
      if (!(xc > 0.3 && yc > 0.3 && xc < n - 0.3 && yc < n - 0.3)) continue;
      const int ci = static_cast<int>(xc), cj = static_cast<int>(yc);
      const CellInfo& info = input.cells[static_cast<size_t>(cj) * n + ci];
      if (info.undefined) continue;
      const uint8_t g = image_row[x];
      if (!near_edge(info, xc, yc, ci, cj, band2)) {
        if (tag.cells(cj, ci) > 0) {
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

double histogram_median(const std::array<int, 256>& histogram, int count) {
  int seen = 0;
  for (int g = 0; g < 256; ++g) {
    seen += histogram[g];
    if (seen > count / 2) return static_cast<double>(g);
  }
  return 255.0;
}

}  // namespace pushlab
