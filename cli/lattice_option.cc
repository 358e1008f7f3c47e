#include "lattice_option.h"

#include <fmt/format.h>

#include "pushlab/io/csv_reader.h"
#include "pushlab/io/input_error.h"
#include "usage_error.h"

namespace pushlab {

std::optional<LatticeAxis> parse_lattice_axis(const std::string& text,
                                              const std::string& option) {
  if (text.empty()) return std::nullopt;
  std::vector<double> values;
  size_t start = 0;
  while (true) {
    const size_t end = text.find(',', start);
    const auto value = parse_finite_double(text.substr(
        start, end == std::string::npos ? std::string::npos : end - start));
    if (!value) {
      values.clear();
      break;
    }
    values.push_back(*value);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  if (values.size() != 1 && values.size() != 3) {
    throw UsageError(fmt::format(
        "{}: expected MIN,MAX,STEP or one value, got '{}'", option, text));
  }
  const LatticeAxis axis = values.size() == 1
                               ? LatticeAxis{values[0], values[0], 0}
                               : LatticeAxis{values[0], values[1], values[2]};
  try {
    check_lattice_axis(axis, option);
  } catch (const SettingError& e) {
    throw UsageError(e.describe([](const std::string& f) { return f; }));
  }
  return axis;
}

void require_lattice_size(const DirectionLattice& lattice, size_t max_cells) {
  if (lattice.size() <= max_cells) return;
  throw UsageError(fmt::format(
      "the hand's lattice has {} theta x {} alpha x {} P_l = {} cells: at most "
      "{} (give coarser --theta, --alpha or --distance steps)",
      lattice.thetas.size(), lattice.alphas.size(), lattice.distances.size(),
      lattice.size(), max_cells));
}

}  // namespace pushlab
