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

CsvShape check_shape(const CsvTable& table, InputProblems& problems) {
  CsvShape shape;
  const auto& header = table.header;
  shape.named = header.size();
  if (shape.named > 1 && header.back().empty()) --shape.named;
  for (size_t i = 0; i < shape.named; ++i) {
    if (header[i].empty()) {
      problems.at_line(table.header_line,
                       fmt::format("header column {} has no name", i + 1));
    }
    for (size_t j = 0; j < i; ++j) {
      if (!header[i].empty() && header[j] == header[i]) {
        problems.at_line(table.header_line,
                         fmt::format("duplicate column '{}'", header[i]));
      }
    }
  }
  if (!table.rows.empty()) {
    const auto& first = table.rows[0];
    shape.trailing = first.size() == shape.named + 1 && blank(first.back());
  }
  const size_t width = shape.named + (shape.trailing ? 1 : 0);
  for (size_t r = 0; r < table.rows.size(); ++r) {
    const auto& row = table.rows[r];
    const long line = table.line_numbers[r];
    bool ok = row.size() == width;
    if (!ok) {
      problems.at_line(
          line,
          count_problem(row.size(), !row.empty() && blank(row.back()), shape,
                        table.line_numbers[0]),
          "the wrong number of cells");
    } else if (shape.trailing && !blank(row.back())) {
      problems.at_line(
          line,
          fmt::format("cell {} '{}' lies past the last named column '{}'; "
                      "expected it empty, as the trailing comma of line {}",
                      width, row.back(), header[shape.named - 1],
                      table.line_numbers[0]),
          "a value past the last named column");
      ok = false;
    }
    shape.row_ok.push_back(ok);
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

}  // namespace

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
  const BiotacColumnPlan plan = plan_biotac_columns(
      header, path, table.header_line, push_finger, options, problems);
  const long long ticks =
      ticks_per_second(options.time_unit, options.manifest, problems);

  BiotacLog log;
  log.file = path;
  log.mapped = !options.columns.empty();
  std::vector<std::vector<double>*> series;
  std::vector<std::string> labels;
  for (const auto& target : plan.targets) {
    series.push_back(target.pdc_finger.empty() ? &log.extra[target.name]
                                               : &log.pdc[target.pdc_finger]);
    labels.push_back(column_label(header[target.column], target.name));
  }
  const std::string time_label =
      plan.time_column < 0 ? "" : column_label(header[plan.time_column], "t");
  const std::string time_expected =
      ticks == 1 ? "a finite number"
                 : fmt::format("a finite number of {}", *options.time_unit);
  std::vector<double> values(plan.targets.size());
  std::vector<long> lines;
  for (size_t r = 0; r < table.rows.size(); ++r) {
    if (!shape.row_ok[r]) continue;
    const auto& row = table.rows[r];
    const long line = table.line_numbers[r];
    bool ok = true;
    double t = 0;
    if (plan.time_column >= 0) {
      const auto v = time_in_seconds(row[plan.time_column], ticks);
      if (v) t = *v;
      if (!v)
        cell_problem(problems, line, time_label, time_expected,
                     row[plan.time_column]);
      ok = v.has_value();
    }
    for (size_t k = 0; k < plan.targets.size(); ++k) {
      const std::string& cell = row[plan.targets[k].column];
      const auto v = parse_finite_double(cell);
      if (v) values[k] = *v;
      if (!v) cell_problem(problems, line, labels[k], "a finite number", cell);
      ok = ok && v.has_value();
    }
    if (!ok) continue;
    log.t.push_back(t);
    lines.push_back(line);
    for (size_t k = 0; k < series.size(); ++k) series[k]->push_back(values[k]);
  }
  if (table.rows.size() < 2) {
    problems.in_file(
        fmt::format("expected at least 2 samples, got {}", table.rows.size()));
  } else if (plan.time_column >= 0 && log.t.size() >= 2) {
    check_times(log.t, lines, problems);
  }
  problems.throw_if_any();
  return log;
}

}  // namespace pushlab
