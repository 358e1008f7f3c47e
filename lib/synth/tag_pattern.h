#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "track/tag_family.h"  // TagFamily, tag_family_names

namespace pushlab {

// The bit image of one tag as the renderer paints it: the tracker's
// TagTemplate, i.e. libapriltag's apriltag_to_image drawing (row index =
// tag-frame y, column index = tag-frame x), with the cells it leaves
// undefined (the corners of the circle families: show what is behind).
//
// Geometry: the quad libapriltag detects (and whose edge is the tag size of
// estimate_tag_pose, i.e. `size_m` in session.yaml) spans `width_at_border`
// cells starting at cell `border_start` in both axes; for tag36h11 that is
// the 8x8 black square inside the 10x10 image whose outer ring is white.
struct TagPattern {
  static constexpr uint8_t kBlack = 0;
  static constexpr uint8_t kWhite = 255;
  static constexpr uint8_t kUndefined = 128;

  std::string family;
  int id = 0;
  int total_width = 0;           // cells per side of the whole image
  int width_at_border = 0;       // cells per side of the detected quad
  int border_start = 0;          // first cell of the detected quad
  bool reversed_border = false;  // white inside the black/white quad edge
  cv::Mat1b cells;  // total_width x total_width: kBlack, kWhite, kUndefined

  // Edge of one cell for a tag whose detected quad has edge `size_m`.
  double cell_size(double size_m) const { return size_m / width_at_border; }
};

// Throws std::invalid_argument for an unknown family or an id out of range.
TagPattern make_tag_pattern(const std::string& family, int id);

}  // namespace pushlab
