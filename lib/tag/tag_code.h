#pragma once

#include <cstdint>
#include <vector>

#include "pushlab/tag/tag_family.h"

namespace pushlab {

enum class TagCell : int8_t { kUndefined = -1, kBlack = 0, kWhite = 1 };

// One id's code as the cell grid libapriltag's family table describes it,
// in cells only: what a tag looks like in metres or pixels is for its users
// (the tracker's template, the generator's renderer) to decide each on its
// own, so that neither can inherit the other's mistake.
//
// The grid is total_width x total_width cells; at(row, col) with row = tag
// y and col = tag x (libapriltag's apriltag_to_image). The quad libapriltag
// detects is the centred square of width_at_border cells; its edge is a
// black ring inside a white one (reversed_border: white inside black).
// Cells that are neither a data bit nor one of those two rings are
// undefined (the corners of the circle families).
struct TagCode {
  int total_width = 0;
  int width_at_border = 0;
  bool reversed_border = false;
  std::vector<TagCell> cells;  // row-major

  TagCell at(int row, int col) const {
    return cells[static_cast<size_t>(row) * total_width + col];
  }
};

// Throws std::invalid_argument for an id out of range.
TagCode tag_code(const TagFamily& family, int id);

}  // namespace pushlab
