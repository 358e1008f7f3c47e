#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "pushlab/io/csv_reader.h"

namespace pushlab {

// One row of a pushes.csv (extract's output, docs/cli.md) as the analysis
// commands read it: the commanded push and its features. A feature that is
// empty, or whose flag (haptic_ok / visual_ok) is 0, is missing, never zero.
struct PushRow {
  long line = 0;        // line in the file, for messages
  std::string session;  // empty when the table has no session column
  double theta_deg = 0, alpha_deg = 0, distance_mm = 0;
  std::optional<double> pk1, pk2, pk3, pk4;
  std::optional<std::array<double, 3>> vr;  // V_r (rad), all three or none
  std::optional<double> delta_deg, trans_mm;
};

struct PushTable {
  std::string file;
  std::vector<PushRow> rows;
  // The feature columns (pk1..pk4, vr_x.., delta_deg, trans_mm, haptic_ok,
  // visual_ok) the table has no column for: a missing column, not cells.
  std::vector<std::string> absent;
};

// "the table has no column pk2" (or "no columns pk2, pk4") for those of
// `needed` that `table` lacks, else empty: what a command that needs them
// says, so that a missing column is not reported as empty cells.
std::string absent_columns_text(const PushTable& table,
                                const std::vector<std::string>& needed);

// Columns are found by name: theta_deg, alpha_deg and distance_mm are
// required; every feature column is optional (absent = missing in every
// row). Throws InputError naming the file, line and column of a bad cell.
PushTable read_push_table(const CsvTable& table);
PushTable read_push_table(const std::string& path);

// The session named in titles: the table's session column (one, or the
// first and how many more), else the file's name.
std::string table_session_name(const PushTable& table);

}  // namespace pushlab
