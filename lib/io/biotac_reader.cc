// biotac.csv, native or `rostopic echo -p` form (docs/session-format.md).
//
// Native (and through session.yaml biotac.columns any CSV layout): read by
// lib/io/biotac_csv_reader.cc; `<finger>_pdc` columns go to BiotacLog::pdc,
// all others to BiotacLog::extra.
//
// ROS: `rostopic echo -p /rh/tactile` of sr_robot_msgs/BiotacAll. The header
// starts with `%time` (nanoseconds), then `field.header.seq`,
// `field.header.stamp`, `field.header.frame_id` (ignored), then per tactile k
// the Biotac fields as `field.tactiles<k>.<field>`. tactiles[k] is finger
// ros_fingers[k]; tactiles beyond that list are ignored. rostopic -p flattens
// every array of numbers into one column per element named `<field><i>`, i
// from 0, using the lengths of the *first* message for the header. The three
// historical layouts of the Biotac message therefore print as:
//  (a) old message `int16 pac0, int16 pac1, ..., int16[19] electrodes`:
//      columns `pac0`, `pac1` (scalars) and `electrodes0..electrodes18`;
//  (b) fixed array `int16[22] pac`: columns `pac0..pac21`, electrodes as (a);
//  (c) variable-length `int16[] pac` / `int16[] electrodes`: again one column
//      per element, as many as the first message had. A later message with
//      another length gives a row with another number of cells, which cannot
//      be realigned; it is rejected naming the line. Other exporters (rosbag
//      to CSV scripts writing Python's str(tuple)) print such an array as one
//      cell `(1, 2, 3)` or `[1, 2, 3]`, quoted or not; a column
//      `field.tactiles<k>.pac` / `.electrodes` holding such cells is accepted
//      too, its length fixed by the first row.
// All map to `<finger>_pac<i>` (i from 0) and `<finger>_e<i>` (i from 1, as
// the native `<finger>_e1..e19`); `tdc`, `tac` become `<finger>_tdc` etc.

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "pushlab/io/biotac_csv.h"
#include "pushlab/io/biotac_log.h"
#include "pushlab/io/biotac_rows.h"
#include "pushlab/io/csv_reader.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/session_manifest.h"

namespace pushlab {
namespace {

std::string trim(const std::string& text) {
  size_t b = 0, e = text.size();
  while (b < e && (text[b] == ' ' || text[b] == '\t' || text[b] == '\r')) {
    ++b;
  }
  while (e > b &&
         (text[e - 1] == ' ' || text[e - 1] == '\t' || text[e - 1] == '\r')) {
    --e;
  }
  return text.substr(b, e - b);
}

void check_push_finger(const BiotacLog& log, const std::string& push_finger,
                       const std::string& column_hint) {
  if (log.pdc.count(push_finger) == 0) {
    std::string have;
    for (const auto& [finger, values] : log.pdc) {
      have += (have.empty() ? "" : ", ") + finger;
    }
    throw_in_file(
        log.file,
        fmt::format("missing column '{}' for push_finger {} "
                    "(PDC columns present: {})",
                    column_hint, push_finger, have.empty() ? "none" : have));
  }
}

// Splits one ROS-export line: commas inside quotes or brackets do not split.
std::vector<std::string> split_ros_line(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false;
  int depth = 0;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cell += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == '(' || c == '[') {
      ++depth;
      cell += c;
    } else if ((c == ')' || c == ']') && depth > 0) {
      --depth;
      cell += c;
    } else if (c == ',' && depth == 0) {
      cells.push_back(trim(cell));
      cell.clear();
    } else {
      cell += c;
    }
  }
  cells.push_back(trim(cell));
  return cells;
}

// One used header column of a ROS export.
struct RosColumn {
  enum class Kind { kScalar, kList };
  size_t index;
  Kind kind;
  std::string name;   // carried name, or list prefix ("ff_pac", "ff_e")
  int list_base = 0;  // first element number for lists
  bool pdc = false;
  std::string finger;
  long list_size = -1;  // set by the first row
};

// A header's tactile or element number; -1 past 9 digits, which no
// BioTac field has (and std::stoi would throw on).
long header_number(const std::string& digits) {
  return digits.size() > 9 ? -1 : std::stol(digits);
}

// The columns of `header` (with "%time" already "time", on line `line` of
// `file`) that carry Biotac fields of the fingers in ros_fingers;
// `push_pdc_column` gets the header name of the push finger's PDC when
// present.
std::vector<RosColumn> ros_columns(const std::vector<std::string>& header,
                                   const std::vector<std::string>& ros_fingers,
                                   const std::string& push_finger,
                                   std::string& push_pdc_column,
                                   const std::string& file, long line) {
  using Kind = RosColumn::Kind;
  static const std::regex tactile_re(R"(field\.tactiles(\d+)\.(\w+))");
  static const std::regex indexed_re(R"((pac|electrodes)(\d+))");
  std::vector<RosColumn> columns;
  for (size_t c = 1; c < header.size(); ++c) {
    std::smatch m;
    if (!std::regex_match(header[c], m, tactile_re)) continue;
    const long k = header_number(m[1].str());
    if (k < 0 || static_cast<size_t>(k) >= ros_fingers.size()) continue;
    const std::string& finger = ros_fingers[k];
    const std::string field = m[2].str();
    if (finger == push_finger && field == "pdc") {
      push_pdc_column = header[c];
    }
    std::smatch im;
    if (field == "pdc") {
      columns.push_back({c, Kind::kScalar, finger, 0, true, finger});
    } else if (field == "pac") {
      columns.push_back({c, Kind::kList, finger + "_pac", 0, false, finger});
    } else if (field == "electrodes") {
      columns.push_back({c, Kind::kList, finger + "_e", 1, false, finger});
    } else if (std::regex_match(field, im, indexed_re)) {
      const long i = header_number(im[2].str());
      if (i < 0) {
        throw_at_line(file, line,
                      fmt::format("column '{}': element number {} is too "
                                  "large; expected field.tactiles<k>.{}<i> "
                                  "with i of at most 9 digits",
                                  header[c], im[2].str(), im[1].str()));
      }
      const std::string name = im[1].str() == "pac"
                                   ? fmt::format("{}_pac{}", finger, i)
                                   : fmt::format("{}_e{}", finger, i + 1);
      columns.push_back({c, Kind::kScalar, name, 0, false, finger});
    } else {
      columns.push_back(
          {c, Kind::kScalar, finger + "_" + field, 0, false, finger});
    }
  }
  return columns;
}

// The channels of the columns once the first row has fixed the lengths of
// the list cells: each one's name and its finger when it is a PDC.
void ros_channels(const std::vector<RosColumn>& columns,
                  std::vector<std::string>& names,
                  std::vector<std::string>& fingers) {
  for (const RosColumn& col : columns) {
    if (col.kind == RosColumn::Kind::kScalar) {
      names.push_back(col.name);
      fingers.push_back(col.pdc ? col.name : "");
      continue;
    }
    for (long i = 0; i < col.list_size; ++i) {
      names.push_back(fmt::format("{}{}", col.name, col.list_base + i));
      fingers.push_back("");
    }
  }
}

// One data line's cells into `rows`; `line_no` and `header` for messages.
void read_ros_row(const std::vector<std::string>& cells,
                  const std::vector<std::string>& header, long line_no,
                  std::vector<RosColumn>& columns, const std::string& file,
                  BiotacRows& rows, std::vector<double>& out) {
  if (cells.size() != header.size()) {
    throw_at_line(
        file, line_no,
        fmt::format("expected {} cells as in the header, got {} (rostopic "
                    "-p names array columns after the first message: a "
                    "variable-length pac/electrodes array changed length?)",
                    header.size(), cells.size()));
  }
  const auto t = time_in_seconds(cells[0], 1000000000LL);
  if (!t) {
    throw_at_line(file, line_no,
                  fmt::format("column '%time': expected integer "
                              "nanoseconds, got '{}'",
                              cells[0]));
  }
  out.clear();
  std::vector<double> values;
  for (RosColumn& col : columns) {
    const std::string& cell = cells[col.index];
    const auto bad = [&](const std::string& what) {
      throw_at_line(file, line_no,
                    fmt::format("column '{}': expected {}, got '{}'",
                                header[col.index], what, cell));
    };
    if (col.kind == RosColumn::Kind::kScalar) {
      const auto v = parse_finite_double(cell);
      if (!v) bad("a finite number");
      out.push_back(*v);
      continue;
    }
    // A list cell: "(1, 2, 3)" or "[1, 2, 3]".
    if (cell.size() < 2 || !((cell.front() == '(' && cell.back() == ')') ||
                             (cell.front() == '[' && cell.back() == ']'))) {
      bad("a list of numbers such as (1, 2, 3)");
    }
    values.clear();
    const std::string inner = trim(cell.substr(1, cell.size() - 2));
    if (!inner.empty()) {
      std::stringstream items(inner);
      std::string item;
      while (std::getline(items, item, ',')) {
        const auto v = parse_finite_double(item);
        if (!v) bad("a list of finite numbers");
        values.push_back(*v);
      }
    }
    if (col.list_size < 0) col.list_size = static_cast<long>(values.size());
    if (static_cast<long>(values.size()) != col.list_size) {
      bad(fmt::format("{} values as in the first sample", col.list_size));
    }
    out.insert(out.end(), values.begin(), values.end());
  }
  if (!rows.has_channels()) {
    std::vector<std::string> names, fingers;
    ros_channels(columns, names, fingers);
    rows.set_channels(names, fingers);
  }
  rows.add(*t, out, line_no);
}

// How messages name the push finger's PDC column when the header lacks it.
std::string missing_pdc_column(const std::vector<std::string>& ros_fingers,
                               const std::string& push_finger) {
  const auto it =
      std::find(ros_fingers.begin(), ros_fingers.end(), push_finger);
  return it == ros_fingers.end()
             ? push_finger + "_pdc (not in biotac.fingers)"
             : fmt::format("field.tactiles{}.pdc",
                           static_cast<int>(it - ros_fingers.begin()));
}

// Line by line; with every row kept the times are checked as the CSV forms'
// are, else a time that does not increase throws for the caller to read the
// file again whole.
BiotacLog read_ros(std::istream& in, const std::string& file,
                   const std::vector<std::string>& ros_fingers,
                   const std::string& push_finger,
                   const BiotacReadOptions& options) {
  BiotacLog log;
  log.file = file;
  log.ros_form = true;
  BiotacRows rows(log, options);
  std::vector<RosColumn> columns;
  std::vector<std::string> header;
  std::string push_pdc_column;
  std::vector<double> values;

  std::string line;
  long line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_no == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) {
      line.erase(0, 3);
    }
    if (trim(line).empty() || line[0] == '#') continue;
    std::vector<std::string> cells = split_ros_line(line);
    if (header.empty()) {
      header = cells;
      header[0] = header[0].substr(1);  // "%time" -> "time"
      columns = ros_columns(header, ros_fingers, push_finger, push_pdc_column,
                            file, line_no);
      continue;
    }
    read_ros_row(cells, header, line_no, columns, file, rows, values);
  }
  if (in.bad()) throw_in_file(file, "read error");
  if (header.empty()) {
    throw_in_file(file, "empty file: expected a header line");
  }
  if (!rows.has_channels()) {  // no rows: the columns as the header has them
    std::vector<std::string> names, fingers;
    ros_channels(columns, names, fingers);
    rows.set_channels(names, fingers);
  }
  if (rows.keeps_all()) {
    InputProblems problems(file);
    check_times(log.t, rows.lines(), problems);
    problems.throw_if_any();
  } else if (log.timeline.rows() < 2 || !rows.times_increase()) {
    rows.throw_streamed_problem(file);  // read whole, the file words more
  }
  if (push_pdc_column.empty()) {
    push_pdc_column = missing_pdc_column(ros_fingers, push_finger);
  }
  check_push_finger(log, push_finger, push_pdc_column);
  rows.finish();
  return log;
}

// biotac.columns and time_unit name CSV columns; a ROS log has its own.
void reject_csv_keys(const std::string& path,
                     const BiotacReadOptions& options) {
  const char* key = !options.columns.empty() ? "biotac.columns"
                    : options.time_unit      ? "biotac.time_unit"
                                             : nullptr;
  if (!key) return;
  throw_at_key(options.manifest, key,
               fmt::format("applies to a CSV log, but {} is `rostopic echo "
                           "-p` output (its %time is nanoseconds, its "
                           "fingers are set by biotac.fingers); expected no "
                           "such key for it",
                           path));
}

}  // namespace

std::optional<double> time_in_seconds(const std::string& text,
                                      long long ticks_per_second) {
  const std::string cell = trim(text);
  long long count = 0;
  const char* b = cell.data();
  const char* e = b + cell.size();
  auto [ptr, ec] = std::from_chars(b, e, count);
  const auto ticks = static_cast<double>(ticks_per_second);
  if (ec == std::errc() && ptr == e) {
    const long long whole = count / ticks_per_second;
    const long long rest = count % ticks_per_second;
    return static_cast<double>(whole) + static_cast<double>(rest) / ticks;
  }
  const auto value = parse_finite_double(cell);
  if (!value) return std::nullopt;
  return *value / ticks;
}

namespace {

// Why the time at i went back, where the log tells: the samples from i on
// repeat earlier ones (a block written twice), or the clock jumped back by
// more than a second (a reset). Empty otherwise.
std::string why_time_went_back(const std::vector<double>& times,
                               const std::vector<long>& lines, size_t i) {
  const auto begin = times.begin();
  const size_t j =
      std::lower_bound(begin, begin + static_cast<long>(i) - 1, times[i]) -
      begin;
  if (j + 1 < i && times[j] == times[i]) {
    size_t k = 1;
    while (i + k < times.size() && j + k < i && times[i + k] == times[j + k]) {
      ++k;
    }
    return fmt::format(
        ": lines {}-{} repeat the times of lines {}-{} (a block written "
        "twice?)",
        lines[i], lines[i + k - 1], lines[j], lines[j + k - 1]);
  }
  constexpr double kResetS = 1.0;
  if (times[i - 1] - times[i] > kResetS) {
    return fmt::format(": the clock went back {} s (a clock reset?)",
                       times[i - 1] - times[i]);
  }
  return {};
}

}  // namespace

void check_times(const std::vector<double>& times,
                 const std::vector<long>& lines, InputProblems& problems) {
  for (size_t i = 1; i < times.size(); ++i) {
    if (!(times[i] > times[i - 1])) {
      const bool repeats = times[i] == times[i - 1];
      problems.at_line(
          lines[i],
          fmt::format("time {} s {} the previous sample's {} s (line "
                      "{}){}; expected strictly increasing times",
                      times[i], repeats ? "repeats" : "goes back before",
                      times[i - 1], lines[i - 1],
                      repeats ? "" : why_time_went_back(times, lines, i)),
          "times that do not increase");
    }
  }
  if (times.size() < 2) {
    problems.in_file(
        fmt::format("expected at least 2 samples, got {}", times.size()));
  }
}

namespace {

// The form from the first line that is not a comment or blank.
bool ros_form(std::istream& in) {
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    if (first && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);
    first = false;
    const std::string trimmed = trim(line);
    if (!trimmed.empty() && trimmed[0] != '#') {
      return line.compare(0, 5, "%time") == 0;
    }
  }
  return false;
}

BiotacLog read_stream(std::istream& in, bool ros, const std::string& path,
                      const std::vector<std::string>& ros_fingers,
                      const std::string& push_finger,
                      const BiotacReadOptions& options) {
  if (ros) return read_ros(in, path, ros_fingers, push_finger, options);
  return read_biotac_csv_stream(in, path, push_finger, options);
}

}  // namespace

// One pass that keeps only what options.keep asks for. A log with a problem
// is then read again with every row in memory, which words the problems as
// a whole file shows them (a block written twice names the lines it
// repeats, a CSV form lists every problem in the order of its checks) --
// up to kWholeRereadBytes: read whole, a file takes ~10 times its size,
// and a long log keeps the first pass's message.
constexpr std::uintmax_t kWholeRereadBytes = 32u << 20;
BiotacLog read_biotac_log(const std::string& path,
                          const std::vector<std::string>& ros_fingers,
                          const std::string& push_finger,
                          const BiotacReadOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_in_file(path, "cannot open file");
  const bool ros = ros_form(in);
  if (ros) reject_csv_keys(path, options);
  in.clear();
  in.seekg(0);
  try {
    return read_stream(in, ros, path, ros_fingers, push_finger, options);
  } catch (const InputError&) {
    std::error_code ec;
    const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
    if (ec || bytes > kWholeRereadBytes) throw;
    BiotacReadOptions whole = options;
    whole.keep.reset();
    whole.sinks.clear();
    std::ifstream again(path, std::ios::binary);
    if (ros) {
      read_ros(again, path, ros_fingers, push_finger, whole);
    } else {
      std::ostringstream buffer;
      buffer << again.rdbuf();
      read_biotac_csv(buffer.str(), path, push_finger, whole);
    }
    throw;  // the file read whole found nothing: the first pass's problem
  }
}

BiotacTimeline BiotacLog::whole() const {
  return timeline.rows() > 0 ? timeline : BiotacTimeline::of(t);
}

}  // namespace pushlab
