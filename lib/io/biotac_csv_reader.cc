// The native and mapped CSV forms of biotac.csv (docs/session-format.md).
// Every problem of the file goes into one InputError, so that a foreign log
// is set right in one round instead of one run per problem.
//
// A trailing comma: scripts that write `value,` for every value end each row
// in an empty cell past the header. When the first row has one cell more than
// the header names and that cell is empty, every row must end so; the column
// is dropped. A header's own trailing empty cell is dropped as well. Any other
// empty cell is an error, as in every CSV of a session.

#include <fmt/format.h>

#include <map>

#include "pushlab/io/biotac_columns.h"
#include "pushlab/io/biotac_csv.h"
#include "pushlab/io/biotac_rows.h"
#include "pushlab/io/csv_reader.h"

namespace pushlab {
namespace {

bool blank(const std::string& cell) {
  return cell.find_first_not_of(" \t\r") == std::string::npos;
}

// The header's named columns and the rows the file's shape lets through.
struct CsvShape {
  size_t named = 0;       // header cells, less a trailing empty one
  bool trailing = false;  // every row ends in an empty cell past them
  std::vector<bool> row_ok;
};

// Why a row has `got` cells, for the message.
std::string count_problem(size_t got, bool last_empty, const CsvShape& shape,
                          long first_line) {
  const size_t width = shape.named + (shape.trailing ? 1 : 0);
  if (shape.trailing && got == shape.named) {
    return fmt::format(
        "expected {} cells as in the header and a trailing comma as on "
        "line {}, got {} without it",
        shape.named, first_line, got);
  }
  const std::string expected =
      fmt::format("expected {} cells as in the header, got {}", width, got);
  if (!shape.trailing && got == shape.named + 1 && last_empty) {
    return expected +
           fmt::format(
               ": this row ends in a comma and line {} does not (a "
               "trailing comma is dropped only when every row has it)",
               first_line);
  }
  if (got < width) return expected + ": a row cut off, or a missing value?";
  return expected + ": a stray separator, or a decimal comma (0,5 for 0.5)?";
}

// The header's named columns; an empty or repeated name is a problem.
size_t check_header(const std::vector<std::string>& header, long line,
                    InputProblems& problems) {
  size_t named = header.size();
  if (named > 1 && header.back().empty()) --named;
  for (size_t i = 0; i < named; ++i) {
    if (header[i].empty()) {
      problems.at_line(line,
                       fmt::format("header column {} has no name", i + 1));
    }
    for (size_t j = 0; j < i; ++j) {
      if (!header[i].empty() && header[j] == header[i]) {
        problems.at_line(line, fmt::format("duplicate column '{}'", header[i]));
      }
    }
  }
  return named;
}

// Whether a row has the shape of the first (`first_line`); the first row
// itself sets shape.trailing.
bool check_row_shape(const std::vector<std::string>& row, long line,
                     const std::vector<std::string>& header, long first_line,
                     CsvShape& shape, InputProblems& problems) {
  const size_t width = shape.named + (shape.trailing ? 1 : 0);
  if (row.size() != width) {
    problems.at_line(
        line,
        count_problem(row.size(), !row.empty() && blank(row.back()), shape,
                      first_line),
        "the wrong number of cells");
    return false;
  }
  if (shape.trailing && !blank(row.back())) {
    problems.at_line(
        line,
        fmt::format("cell {} '{}' lies past the last named column '{}'; "
                    "expected it empty, as the trailing comma of line {}",
                    width, row.back(), header[shape.named - 1], first_line),
        "a value past the last named column");
    return false;
  }
  return true;
}

bool trailing_comma(const std::vector<std::string>& first_row, size_t named) {
  return first_row.size() == named + 1 && blank(first_row.back());
}

CsvShape check_shape(const CsvTable& table, InputProblems& problems) {
  CsvShape shape;
  shape.named = check_header(table.header, table.header_line, problems);
  if (!table.rows.empty()) {
    shape.trailing = trailing_comma(table.rows[0], shape.named);
  }
  for (size_t r = 0; r < table.rows.size(); ++r) {
    shape.row_ok.push_back(check_row_shape(table.rows[r], table.line_numbers[r],
                                           table.header, table.line_numbers[0],
                                           shape, problems));
  }
  return shape;
}

long long ticks_per_second(const std::optional<std::string>& unit,
                           const std::string& manifest,
                           InputProblems& problems) {
  static const std::map<std::string, long long> ticks{
      {"s", 1}, {"ms", 1000}, {"us", 1000000}, {"ns", 1000000000}};
  if (!unit) return 1;
  const auto it = ticks.find(*unit);
  if (it != ticks.end()) return it->second;
  problems.at_key(
      manifest, "biotac.time_unit",
      fmt::format("expected one of s | ms | us | ns, got '{}'", *unit));
  return 1;
}

// "column 'pdc' (ff_pdc)" for a mapped column, "column 'ff_pdc'" otherwise.
std::string column_label(const std::string& column, const std::string& name) {
  return column == name ? fmt::format("column '{}'", column)
                        : fmt::format("column '{}' ({})", column, name);
}

// One cell's problem; `kind` groups those of one column.
void cell_problem(InputProblems& problems, long line, const std::string& label,
                  const std::string& expected, const std::string& cell) {
  const std::string what = fmt::format("{}: expected {}", label, expected);
  problems.at_line(
      line,
      fmt::format(
          "{}, got '{}'{}", what, cell,
          blank(cell) ? " (an empty cell: leave a missing sample out)" : ""),
      what);
}

// What turns a row's cells into a time and values: the plan and how its
// cells are named in messages.
struct RowReader {
  BiotacColumnPlan plan;
  long long ticks = 1;
  std::vector<std::string> labels;
  std::string time_label;
  std::string time_expected;

  RowReader(const std::vector<std::string>& header, const std::string& path,
            long header_line, const std::string& push_finger,
            const BiotacReadOptions& options, InputProblems& problems) {
    plan = plan_biotac_columns(header, path, header_line, push_finger, options,
                               problems);
    ticks = ticks_per_second(options.time_unit, options.manifest, problems);
    for (const auto& target : plan.targets) {
      labels.push_back(column_label(header[target.column], target.name));
    }
    if (plan.time_column >= 0) {
      time_label = column_label(header[plan.time_column], "t");
    }
    time_expected =
        ticks == 1 ? "a finite number"
                   : fmt::format("a finite number of {}", *options.time_unit);
  }

  void set_channels(BiotacRows& rows) const {
    std::vector<std::string> names, fingers;
    for (const auto& target : plan.targets) {
      names.push_back(target.name);
      fingers.push_back(target.pdc_finger);
    }
    rows.set_channels(names, fingers);
  }

  // The row's time and values; false (each bad cell a problem) otherwise.
  bool read(const std::vector<std::string>& row, long line, double& t,
            std::vector<double>& values, InputProblems& problems) const {
    bool ok = true;
    t = 0;
    if (plan.time_column >= 0) {
      const auto v = time_in_seconds(row[plan.time_column], ticks);
      if (v) t = *v;
      if (!v)
        cell_problem(problems, line, time_label, time_expected,
                     row[plan.time_column]);
      ok = v.has_value();
    }
    values.resize(plan.targets.size());
    for (size_t k = 0; k < plan.targets.size(); ++k) {
      const std::string& cell = row[plan.targets[k].column];
      const auto v = parse_finite_double(cell);
      if (v) values[k] = *v;
      if (!v) cell_problem(problems, line, labels[k], "a finite number", cell);
      ok = ok && v.has_value();
    }
    return ok;
  }
};

}  // namespace

// Every row in memory: the problems in the order of the checks (the shape of
// every row, the columns, the cells, the times), as the fallback of
// read_biotac_csv_stream.
BiotacLog read_biotac_csv(const std::string& text, const std::string& path,
                          const std::string& push_finger,
                          const BiotacReadOptions& options) {
  CsvReadOptions csv;
  csv.check_shape = false;
  const CsvTable table = parse_csv(text, path, csv);
  InputProblems problems(path);
  const CsvShape shape = check_shape(table, problems);
  const std::vector<std::string> header(table.header.begin(),
                                        table.header.begin() + shape.named);
  const RowReader reader(header, path, table.header_line, push_finger, options,
                         problems);
  BiotacLog log;
  log.file = path;
  log.mapped = !options.columns.empty();
  BiotacReadOptions all;  // every row, no sinks
  BiotacRows rows(log, all);
  reader.set_channels(rows);
  std::vector<double> values;
  double t = 0;
  for (size_t r = 0; r < table.rows.size(); ++r) {
    if (!shape.row_ok[r]) continue;
    const long line = table.line_numbers[r];
    if (reader.read(table.rows[r], line, t, values, problems)) {
      rows.add(t, values, line);
    }
  }
  if (table.rows.size() < 2) {
    problems.in_file(
        fmt::format("expected at least 2 samples, got {}", table.rows.size()));
  } else if (reader.plan.time_column >= 0 && log.t.size() >= 2) {
    check_times(log.t, rows.lines(), problems);
  }
  problems.throw_if_any();
  return log;
}

// One pass, one row in memory at a time. Any problem throws InputError in
// whatever order the pass met it; the caller then reads the file whole for
// the message (read_biotac_csv).
BiotacLog read_biotac_csv_stream(std::istream& in, const std::string& path,
                                 const std::string& push_finger,
                                 const BiotacReadOptions& options) {
  CsvRecordStream records(in, path);
  std::vector<std::string> cells;
  long header_line = 0;
  if (!records.next(cells, header_line)) {
    throw_in_file(path, "empty file: expected a header line");
  }
  const std::vector<std::string> all_cells =
      csv_header(cells, path, header_line, false);
  InputProblems problems(path);
  CsvShape shape;
  shape.named = check_header(all_cells, header_line, problems);
  const std::vector<std::string> header(all_cells.begin(),
                                        all_cells.begin() + shape.named);
  const RowReader reader(header, path, header_line, push_finger, options,
                         problems);
  problems.throw_if_any();
  BiotacLog log;
  log.file = path;
  log.mapped = !options.columns.empty();
  BiotacRows rows(log, options);
  reader.set_channels(rows);
  std::vector<double> values;
  double t = 0;
  long first_line = 0, line = 0, count = 0;
  while (records.next(cells, line)) {
    if (count++ == 0) {
      first_line = line;
      shape.trailing = trailing_comma(cells, shape.named);
    }
    if (!check_row_shape(cells, line, all_cells, first_line, shape, problems) ||
        !reader.read(cells, line, t, values, problems)) {
      problems.throw_if_any();
    }
    rows.add(t, values, line);
  }
  if (count < 2 || !rows.times_increase()) {
    rows.throw_streamed_problem(path);  // read whole, the file words more
  }
  rows.finish();
  return log;
}

}  // namespace pushlab
