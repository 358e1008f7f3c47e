#pragma once

#include <opencv2/core.hpp>

#include "pushlab/tag/tag_family.h"  // TagFamily, tag_family_names

namespace pushlab {

// The tracker's known image of one tag in its own frame, for photometric
// alignment, made from lib/tag's cell grid (the generator makes its own).
// cells(row, col): 0 black, 1 white, -1 undefined (circle family corners);
// row = tag-frame y, col = tag-frame x (libapriltag's apriltag_to_image). The
// detected quad (edge = tag size) spans cells [border_start, border_start +
// width_at_border) on both axes: for tag36h11 the 8x8 black square inside
// the 10x10 image whose outer ring is white.
struct TagTemplate {
  int total_width = 0;
  int width_at_border = 0;
  int border_start = 0;
  bool reversed_border = false;  // white inside the black/white quad edge
  cv::Mat1s cells;

  // Cell edge in metres for a detected quad of edge size_m.
  double cell_size(double size_m) const { return size_m / width_at_border; }
};

// Throws std::invalid_argument for an id out of range.
TagTemplate make_tag_template(const TagFamily& family, int id);

}  // namespace pushlab
