// pushes.csv (docs/session-format.md): required push_id, t_start, theta_deg,
// alpha_deg, distance_mm; optional sequence (default 0), repeat (integer,
// empty = none), label (text), spring_disp_mm (number, empty = none). Every
// other column is carried as text, in file order.

#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "pushlab/io/csv_reader.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/push_log.h"
#include "pushlab/io/time_text.h"

namespace pushlab {

PushLog read_push_log(const std::string& path) {
  return push_log_from_table(read_csv(path));
}

PushLog push_log_from_table(const CsvTable& table) {
  const std::string& path = table.file;
  PushLog log;
  log.file = path;
  const int id_col = table.require_column("push_id");
  const int t_col = table.require_column("t_start");
  const int theta_col = table.require_column("theta_deg");
  const int alpha_col = table.require_column("alpha_deg");
  const int distance_col = table.require_column("distance_mm");
  const int sequence_col = table.column("sequence");
  const int repeat_col = table.column("repeat");
  const int label_col = table.column("label");
  const int spring_col = table.column("spring_disp_mm");
  const std::vector<int> standard{id_col,     t_col,        theta_col,
                                  alpha_col,  distance_col, sequence_col,
                                  repeat_col, label_col,    spring_col};
  std::vector<int> carried;
  for (size_t c = 0; c < table.header.size(); ++c) {
    if (std::find(standard.begin(), standard.end(), static_cast<int>(c)) ==
        standard.end()) {
      carried.push_back(static_cast<int>(c));
      log.carried_columns.push_back(table.header[c]);
    }
  }

  std::map<long long, long> first_line;  // push_id -> line
  for (size_t r = 0; r < table.rows.size(); ++r) {
    PushCommand push;
    push.line = table.line_numbers[r];
    push.push_id = table.integer(r, id_col);
    const auto [it, fresh] = first_line.emplace(push.push_id, push.line);
    if (!fresh) {
      throw_at_line(path, push.line,
                    fmt::format("duplicate push_id {} (first on line {}); "
                                "expected unique push ids",
                                push.push_id, it->second));
    }
    push.t_start = table.number(r, t_col);
    push.theta_deg = table.number(r, theta_col);
    push.alpha_deg = table.number(r, alpha_col);
    push.distance_mm = table.number(r, distance_col);
    if (!(push.distance_mm > 0)) {
      throw_at_line(path, push.line,
                    fmt::format("column 'distance_mm': expected a positive "
                                "push distance, got '{}'",
                                table.rows[r][distance_col]));
    }
    if (sequence_col >= 0) push.sequence = table.integer(r, sequence_col);
    if (repeat_col >= 0 && table.optional_number(r, repeat_col)) {
      push.repeat = table.integer(r, repeat_col);
    }
    if (label_col >= 0) push.label = table.rows[r][label_col];
    if (spring_col >= 0)
      push.spring_disp_mm = table.optional_number(r, spring_col);
    for (int c : carried) push.carried.push_back(table.rows[r][c]);
    log.pushes.push_back(std::move(push));
  }
  if (log.pushes.empty()) {
    throw_in_file(path,
                  "no pushes: expected at least one row after the "
                  "header");
  }
  return log;
}

namespace {

// Up to kListed messages, then one counting the rest.
void add_listed(std::vector<std::string>& out, std::vector<std::string> found,
                const std::string& file, const std::string& what) {
  constexpr size_t kListed = 10;
  for (size_t k = 0; k < found.size() && k < kListed; ++k) {
    out.push_back(std::move(found[k]));
  }
  if (found.size() > kListed) {
    out.push_back(
        fmt::format("{}: {} more {}", file, found.size() - kListed, what));
  }
}

}  // namespace

std::vector<std::string> push_log_warnings(const PushLog& log, double lead,
                                           double tail) {
  std::vector<std::string> unsorted, overlaps;
  const auto& p = log.pushes;
  for (size_t i = 1; i < p.size(); ++i) {
    if (p[i].t_start < p[i - 1].t_start) {
      unsorted.push_back(fmt::format(
          "{}:{}: push {} (t_start {} s) comes after push {} (t_start {} s, "
          "line {}): rows not in time order; they are used in the file's "
          "order",
          log.file, p[i].line, p[i].push_id, seconds_text(p[i].t_start),
          p[i - 1].push_id, seconds_text(p[i - 1].t_start), p[i - 1].line));
    }
  }
  std::vector<const PushCommand*> by_time;
  for (const PushCommand& c : p) by_time.push_back(&c);
  std::stable_sort(by_time.begin(), by_time.end(),
                   [](const PushCommand* a, const PushCommand* b) {
                     return a->t_start < b->t_start;
                   });
  for (size_t i = 1; i < by_time.size(); ++i) {
    const PushCommand& a = *by_time[i - 1];
    const PushCommand& b = *by_time[i];
    const double overlap = (a.t_start + tail) - (b.t_start + lead);
    if (overlap > 0) {
      overlaps.push_back(fmt::format(
          "{}:{}: push {}'s window [{}, {}] s overlaps push {}'s [{}, {}] s "
          "(line {}) by {:.3g} s: each push's features include the other's "
          "motion",
          log.file, b.line, b.push_id, seconds_text(b.t_start + lead),
          seconds_text(b.t_start + tail), a.push_id,
          seconds_text(a.t_start + lead), seconds_text(a.t_start + tail),
          a.line, overlap));
    }
  }
  std::vector<std::string> out;
  add_listed(out, std::move(unsorted), log.file, "rows out of time order");
  add_listed(out, std::move(overlaps), log.file, "overlapping push windows");
  return out;
}

}  // namespace pushlab
