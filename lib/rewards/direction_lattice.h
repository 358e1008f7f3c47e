#pragma once

// The push commands a hand can be given in a search for the best direction:
// every theta x alpha x P_l of evenly stepped ranges (docs/methods.md 10).

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "pushlab/io/push_table_reader.h"

namespace pushlab {

// lo, lo + step, ..., hi; step 0 means lo alone (lo = hi).
struct LatticeAxis {
  double lo = 0, hi = 0, step = 0;
  std::vector<double> values() const;
};

// Throws SettingError naming `field` unless lo <= hi, step >= 0, step > 0
// when lo < hi, and (hi - lo) / step is a whole number of at most 1000.
void check_lattice_axis(const LatticeAxis& axis, const std::string& field);

struct DirectionLattice {
  std::vector<double> thetas, alphas, distances;  // ascending

  size_t size() const {
    return thetas.size() * alphas.size() * distances.size();
  }
  // Cells in the thesis's order (Algorithm 1, the multi-direction grids):
  // P_l outermost, then theta, then alpha, each ascending.
  size_t index(size_t theta, size_t alpha, size_t distance) const {
    return (distance * thetas.size() + theta) * alphas.size() + alpha;
  }
  // (theta_deg, alpha_deg, P_l mm) of cell `cell`.
  Eigen::Vector3d command(size_t cell) const;
  // (theta, alpha, P_l) positions of a cell.
  std::array<size_t, 3> position(size_t cell) const;
  // The cell of a command, if it lies on the lattice (within 1e-9 deg/mm).
  std::optional<size_t> find(double theta_deg, double alpha_deg,
                             double distance_mm) const;
  // Chebyshev distance in cells: 1 for every one of the 26 (8 at one P_l)
  // neighbours.
  long cell_distance(size_t a, size_t b) const;
};

DirectionLattice make_lattice(const LatticeAxis& theta,
                              const LatticeAxis& alpha,
                              const LatticeAxis& distance);

// The lattice of a table's commanded directions per axis: from its smallest
// to its largest value by the smallest difference between two of them.
// Throws InputError naming `file` when a value is off that step.
LatticeAxis axis_of_pushes(const std::vector<PushRow>& rows, int axis,
                           const std::string& file);

}  // namespace pushlab
