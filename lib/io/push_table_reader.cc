#include "pushlab/io/push_table_reader.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "pushlab/io/input_error.h"

namespace pushlab {
namespace {

// A flag column (0/1); absent means "not flagged".
bool flagged_off(const CsvTable& t, size_t row, int column) {
  if (column < 0) return false;
  const auto v = t.optional_number(row, column);
  if (!v) return false;
  if (*v != 0 && *v != 1) {
    throw_at_line(t.file, t.line_numbers[row],
                  fmt::format("column '{}': expected 0 or 1, got '{}'",
                              t.header[column], t.rows[row][column]));
  }
  return *v == 0;
}

std::optional<double> optional_cell(const CsvTable& t, size_t row, int column) {
  return column < 0 ? std::nullopt : t.optional_number(row, column);
}

}  // namespace

PushTable read_push_table(const CsvTable& t) {
  const int theta = t.require_column("theta_deg");
  const int alpha = t.require_column("alpha_deg");
  const int distance = t.require_column("distance_mm");
  const int session = t.column("session");
  const int pk[4] = {t.column("pk1"), t.column("pk2"), t.column("pk3"),
                     t.column("pk4")};
  const int vr[3] = {t.column("vr_x"), t.column("vr_y"), t.column("vr_z")};
  const int delta = t.column("delta_deg"), trans = t.column("trans_mm");
  const int haptic_ok = t.column("haptic_ok"),
            visual_ok = t.column("visual_ok");

  PushTable out;
  out.file = t.file;
  for (const char* name : {"pk1", "pk2", "pk3", "pk4", "vr_x", "vr_y", "vr_z",
                           "delta_deg", "trans_mm"}) {
    if (t.column(name) < 0) out.absent.push_back(name);
  }
  out.rows.reserve(t.rows.size());
  for (size_t r = 0; r < t.rows.size(); ++r) {
    PushRow p;
    p.line = t.line_numbers[r];
    if (session >= 0) p.session = t.rows[r][session];
    p.theta_deg = t.number(r, theta);
    p.alpha_deg = t.number(r, alpha);
    p.distance_mm = t.number(r, distance);
    // Cells are parsed even when flagged off, so a malformed table is
    // reported rather than hidden behind its flag.
    std::optional<double> pks[4], v[3];
    for (int k = 0; k < 4; ++k) pks[k] = optional_cell(t, r, pk[k]);
    for (int k = 0; k < 3; ++k) v[k] = optional_cell(t, r, vr[k]);
    const auto d = optional_cell(t, r, delta);
    const auto tr = optional_cell(t, r, trans);
    if (!flagged_off(t, r, haptic_ok)) {
      p.pk1 = pks[0];
      p.pk2 = pks[1];
      p.pk3 = pks[2];
      p.pk4 = pks[3];
    }
    if (!flagged_off(t, r, visual_ok)) {
      if (v[0] && v[1] && v[2])
        p.vr = std::array<double, 3>{*v[0], *v[1], *v[2]};
      p.delta_deg = d;
      p.trans_mm = tr;
    }
    out.rows.push_back(std::move(p));
  }
  return out;
}

std::string absent_columns_text(const PushTable& table,
                                const std::vector<std::string>& needed) {
  std::vector<std::string> lacking;
  for (const std::string& c : needed) {
    if (std::find(table.absent.begin(), table.absent.end(), c) !=
        table.absent.end())
      lacking.push_back(c);
  }
  if (lacking.empty()) return "";
  return fmt::format("the table has no column{} {}",
                     lacking.size() == 1 ? "" : "s", fmt::join(lacking, ", "));
}

PushTable read_push_table(const std::string& path) {
  return read_push_table(read_csv(path));
}

std::string table_session_name(const PushTable& table) {
  std::set<std::string> names;
  for (const PushRow& p : table.rows) {
    if (!p.session.empty()) names.insert(p.session);
  }
  if (names.empty())
    return std::filesystem::path(table.file).filename().string();
  if (names.size() == 1) return *names.begin();
  return fmt::format("{} + {} more sessions", *names.begin(), names.size() - 1);
}

}  // namespace pushlab
