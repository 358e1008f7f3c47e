#pragma once

// The hand's limits as options (--theta, --alpha, --distance of suggest and
// explore): "MIN,MAX,STEP" or a single value.

#include <optional>
#include <string>

#include "pushlab/rewards/direction_lattice.h"

namespace pushlab {

// Lattices larger than this are refused: the believed best's interval draws
// from the joint posterior of every cell.
constexpr size_t kMaxSuggestCells = 2000;

// Empty text: not given. Throws UsageError naming `option` for anything but
// one number or three with MIN <= MAX and a whole number of STEPs.
std::optional<LatticeAxis> parse_lattice_axis(const std::string& text,
                                              const std::string& option);

// Throws UsageError when the lattice has more than `max_cells` cells.
void require_lattice_size(const DirectionLattice& lattice, size_t max_cells);

}  // namespace pushlab
