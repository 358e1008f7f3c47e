#pragma once

// Which pixels of a frame the photometric refinement fits: those near an
// edge between cells of different value under a pose, and the grey levels
// of the cell interiors. Internal to the track stage.

#include <array>
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <vector>

#include "pushlab/io/camera_model.h"
#include "pushlab/track/photometric_model.h"
#include "pushlab/track/tag_pose.h"

namespace pushlab {

// Inclusive pixel bounds, clipped to the image.
struct PixelBox {
  int x0, y0, x1, y1;
};

// The undistorted normalised ray of every pixel, computed per tile of
// 64 x 64 pixels on first use: the iterative undistortion of a whole 720p
// frame took ~0.3 s of CPU, and a tag covers a few tiles. Thread-safe.
class RayTable {
 public:
  explicit RayTable(const CameraModel& camera);
  // Makes the rays of the box's pixels ready.
  void prepare(const PixelBox& box) const;
  // Row y, ready where prepare() made it so.
  const cv::Vec2d* row(int y) const {
    return rays_.data() + static_cast<size_t>(y) * width_;
  }

 private:
  static constexpr int kTile = 64;
  void compute_tile(int tx, int ty) const;

  CameraModel camera_;
  int width_, height_, tiles_x_, tiles_y_;
  mutable std::vector<cv::Vec2d> rays_;
  std::unique_ptr<std::once_flag[]> once_;
};

// Image bounding box of the whole template under the context's pose.
PixelBox template_box(const CameraModel& camera, const FrameContext& context);

// Per cell, once per template: the white 3x3 neighbours, the neighbours of
// the other value and whether any is undefined.
struct CellInfo {
  uint16_t white = 0, other = 0;
  bool undefined = false;
};
std::vector<CellInfo> cell_neighbourhoods(const TagTemplate& tag);

// The pixels near an edge between cells of different value, and grey-level
// histograms of the cell interiors (for their medians).
struct EdgeSamples {
  std::vector<PixelData> pixels;
  std::array<int, 256> black{}, white{};
  int black_count = 0, white_count = 0;
};

// The parts of one frame's scans that do not change between them.
struct ScanInput {
  const cv::Mat1b& image;
  const RayTable& rays;  // prepared over the box
  const std::vector<CellInfo>& cells;
  const FrameContext& context;
};

// Every stride-th pixel of the box (a grid anchored to the image) within
// band cells of an edge under the context's pose.
EdgeSamples scan_edges(const ScanInput& input, const PixelBox& box, double band,
                       int stride);

// A big tag is scanned on a coarser pixel grid, leaving at least 1.3x the
// pixels kept (edge bands cover ~2 band_px / cell_px of the tag).
int scan_stride(int max_pixels, double band_px, const PixelBox& box,
                double cell_px);

// A random (by position) subsample of at most max_pixels (0: all).
void subsample(std::vector<PixelData>& pixels, int max_pixels);

// The value of rank count / 2, as nth_element would pick it.
double histogram_median(const std::array<int, 256>& histogram, int count);

}  // namespace pushlab
