#pragma once

#include <optional>
#include <string>
#include <vector>

namespace pushlab {

// One action pair of pushes.csv: forward push from t_start, then move back.
struct PushCommand {
  long long push_id = 0;
  double t_start = 0;
  double theta_deg = 0;
  double alpha_deg = 0;
  double distance_mm = 0;
  long long sequence = 0;
  std::optional<long long> repeat;
  std::string label;
  std::optional<double> spring_disp_mm;
  std::vector<std::string> carried;  // values of PushLog::carried_columns
  long line = 0;                     // line in pushes.csv, for messages
};

struct PushLog {
  std::string file;
  std::vector<std::string> carried_columns;  // every non-standard column
  std::vector<PushCommand> pushes;           // in file order
};

// Reads pushes.csv strictly (unique push_id, finite numbers).
PushLog read_push_log(const std::string& path);

struct CsvTable;
// The same checks on a table from elsewhere (a bag's push topic); messages
// name table.file and its line numbers.
PushLog push_log_from_table(const CsvTable& table);

// Warnings about the log's order: a row whose t_start is before the row
// above it (rows are used in the file's order), and a push whose window
// [t_start + lead, t_start + tail] overlaps the next push's in time (each
// push's features then include the other's motion). At most 10 of each,
// then a count.
std::vector<std::string> push_log_warnings(const PushLog& log, double lead,
                                           double tail);

}  // namespace pushlab
