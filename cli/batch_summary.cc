// summary.csv of `pushlab batch`: one row per session, read back from the
// outputs its steps wrote, and the records (batch.json, report.json) that
// resuming and `pushlab merge` work from.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "batch.h"
#include "pushlab/io/csv_reader.h"
#include "pushlab/io/csv_writer.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/output_dir.h"
#include "pushlab/rewards/reward_map.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace pushlab {
namespace {

// The fitted parameters summary.csv carries: column stem -> (law, y, param).
struct FitColumn {
  const char* stem;
  const char* law;
  const char* y;
  const char* param;
};
constexpr FitColumn kFitColumns[] = {
    {"pk1_slope", "distance", "pk1", "slope"},
    {"delta_slope", "distance", "delta_deg", "slope"},
    {"trans_slope", "distance", "trans_mm", "slope"},
    {"amplitude_deg", "direction", "delta_deg", "amplitude"},
    {"phase_deg", "direction", "delta_deg", "phase_deg"},
    {"rot_err_slope", "distance", "rot_err_deg", "slope"},
    {"stiffness_slope", "stiffness", "", "slope"},
    {"force_balance_slope", "force_balance", "", "slope"},
};

json read_json(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw_in_file(path.string(), "cannot be read");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw_in_file(path.string(), fmt::format("not valid JSON: {}", e.what()));
  }
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// pushes, usable, slips and the mean tracked fraction from pushes.csv.
void read_pushes(const fs::path& file, std::map<std::string, json>& row) {
  const CsvTable t = read_csv(file.string());
  const int haptic = t.column("haptic_ok"), visual = t.column("visual_ok");
  const int slip = t.column("slip"), tracked = t.column("tracked_frac");
  long usable = 0, slips = 0;
  double tracked_sum = 0;
  long tracked_n = 0;
  for (size_t r = 0; r < t.rows.size(); ++r) {
    const auto flag = [&](int c) {
      return c >= 0 && t.optional_number(r, c).value_or(0) == 1;
    };
    const bool is_slip = flag(slip);
    slips += is_slip;
    usable += flag(haptic) && flag(visual) && !is_slip;
    if (tracked >= 0) {
      if (const auto v = t.optional_number(r, tracked)) {
        tracked_sum += *v;
        ++tracked_n;
      }
    }
  }
  row["pushes"] = static_cast<long>(t.rows.size());
  row["usable"] = usable;
  row["slips"] = slips;
  if (tracked_n > 0) row["tracked_frac_mean"] = tracked_sum / tracked_n;
}

void read_track(const fs::path& file, std::map<std::string, json>& row) {
  const CsvTable t = read_csv(file.string());
  const int detected = t.require_column("detected");
  const int reproj = t.require_column("reproj_px");
  long found = 0;
  std::vector<double> errors;
  for (size_t r = 0; r < t.rows.size(); ++r) {
    if (t.optional_number(r, detected).value_or(0) != 1) continue;
    ++found;
    if (const auto e = t.optional_number(r, reproj)) errors.push_back(*e);
  }
  row["frames"] = static_cast<long>(t.rows.size());
  if (!t.rows.empty()) {
    row["detected_frac"] = static_cast<double>(found) / t.rows.size();
  }
  if (!errors.empty()) row["reproj_px_median"] = median(errors);
}

// The best combined cell; with several distances, the best of their maps.
void read_best(const fs::path& dir, std::map<std::string, json>& row) {
  std::vector<fs::path> files;
  if (fs::exists(dir / "best.json")) files.push_back(dir / "best.json");
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_directory() && fs::exists(e.path() / "best.json")) {
      files.push_back(e.path() / "best.json");
    }
  }
  std::sort(files.begin(), files.end());
  std::optional<json> best;
  for (const fs::path& f : files) {
    const json j = read_json(f);
    const json& grid = j.at(reward_key(RewardKind::kCombined)).at("grid");
    if (!grid.contains("value") || !grid["value"].is_number()) continue;
    if (!best ||
        grid["value"].get<double>() > best->at("grid")["value"].get<double>()) {
      best = json{{"grid", grid},
                  {"distance_mm", j.value("distance_mm", json(nullptr))}};
    }
  }
  if (!best) return;
  row["best_theta_deg"] = (*best)["grid"]["theta_deg"];
  row["best_alpha_deg"] = (*best)["grid"]["alpha_deg"];
  row["best_r_total"] = (*best)["grid"]["value"];
  if ((*best)["distance_mm"].is_number()) {
    row["best_distance_mm"] = (*best)["distance_mm"];
  }
}

void read_fits(const fs::path& file, std::map<std::string, json>& row) {
  const CsvTable t = read_csv(file.string());
  const int law = t.require_column("law"), y = t.require_column("y");
  const int param = t.require_column("param"),
            value = t.require_column("value");
  const int low = t.require_column("ci_low"),
            high = t.require_column("ci_high");
  for (const FitColumn& c : kFitColumns) {
    for (size_t r = 0; r < t.rows.size(); ++r) {
      const auto& cells = t.rows[r];
      if (cells[law] != c.law || cells[param] != c.param) continue;
      if (*c.y && cells[y] != c.y) continue;
      const std::string stem = c.stem;
      if (const auto v = t.optional_number(r, value)) row[stem] = *v;
      if (const auto v = t.optional_number(r, low)) row[stem + "_ci_low"] = *v;
      if (const auto v = t.optional_number(r, high)) {
        row[stem + "_ci_high"] = *v;
      }
      break;  // the first group fitted (fit's own order)
    }
  }
}

// Repeatability (section 4.3): the commands and the largest CV of pk1 and
// of delta over them.
void read_repeatability(const fs::path& file,
                        std::map<std::string, json>& row) {
  const CsvTable t = read_csv(file.string());
  const int feature = t.require_column("feature"), cv = t.require_column("cv");
  long commands = 0;
  std::map<std::string, double> largest;
  for (size_t r = 0; r < t.rows.size(); ++r) {
    const std::string& name = t.rows[r][feature];
    commands += name == "pk1";
    if (name != "pk1" && name != "delta_deg") continue;
    if (const auto v = t.optional_number(r, cv)) {
      const auto [it, fresh] = largest.emplace(name, *v);
      if (!fresh) it->second = std::max(it->second, *v);
    }
  }
  row["repeat_commands"] = commands;
  if (largest.count("pk1")) row["pk1_cv_max"] = largest["pk1"];
  if (largest.count("delta_deg")) row["delta_cv_max"] = largest["delta_deg"];
}

// Robustness (section 4.7): the disturbances found and how many the grasp
// held.
void read_disturbances(const fs::path& file, std::map<std::string, json>& row) {
  const CsvTable t = read_csv(file.string());
  const int held = t.require_column("held");
  long count = 0;
  for (size_t r = 0; r < t.rows.size(); ++r) {
    count += t.optional_number(r, held).value_or(0) == 1;
  }
  row["disturbances"] = static_cast<long>(t.rows.size());
  row["disturbances_held"] = count;
}

std::string cell_text(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number()) return format_number(v.get<double>());
  return "";
}

}  // namespace

const std::vector<std::string>& summary_columns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c{"session",
                               "experiment",
                               "manipulation",
                               "status",
                               "error",
                               "pushes",
                               "usable",
                               "slips",
                               "frames",
                               "detected_frac",
                               "reproj_px_median",
                               "tracked_frac_mean",
                               "best_theta_deg",
                               "best_alpha_deg",
                               "best_distance_mm",
                               "best_r_total",
                               "repeat_commands",
                               "pk1_cv_max",
                               "delta_cv_max",
                               "disturbances",
                               "disturbances_held"};
    for (const FitColumn& f : kFitColumns) {
      c.push_back(f.stem);
      c.push_back(std::string(f.stem) + "_ci_low");
      c.push_back(std::string(f.stem) + "_ci_high");
    }
    c.push_back("log");
    c.push_back("dir");
    return c;
  }();
  return columns;
}

std::map<std::string, json> summary_row(const fs::path& session_report) {
  std::map<std::string, json> row;
  // Each output is read only if its step got that far; a bad output is a
  // gap in the row, not a failed batch.
  const auto attempt = [&](const fs::path& p, auto read) {
    if (!fs::exists(p)) return;
    try {
      read(p, row);
    } catch (const std::exception&) {
    }
  };
  attempt(session_report / "extract" / "pushes.csv", read_pushes);
  attempt(session_report / "extract" / "track.csv", read_track);
  attempt(session_report / "reward-map", read_best);
  attempt(session_report / "fit" / "fits.csv", read_fits);
  attempt(session_report / "repeatability" / "repeatability.csv",
          read_repeatability);
  attempt(session_report / "robustness" / "disturbances.csv",
          read_disturbances);
  return row;
}

std::string summary_csv(const std::vector<SessionOutcome>& outcomes) {
  CsvWriter csv(summary_columns());
  for (const SessionOutcome& o : outcomes) {
    std::map<std::string, json> row = o.summary;
    row["session"] = o.id;
    row["experiment"] = o.experiment;
    row["manipulation"] = o.manipulation;
    row["status"] = o.ok ? "ok" : "failed";
    row["error"] = o.error;
    row["log"] = o.id + "/log.txt";
    row["dir"] = o.dir;
    for (const std::string& c : summary_columns()) {
      const auto it = row.find(c);
      csv.cell(it == row.end() ? std::string() : cell_text(it->second));
    }
    csv.end_row();
  }
  return csv.text();
}

json outcome_json(const SessionOutcome& o) {
  json summary = json::object();
  for (const auto& [k, v] : o.summary) summary[k] = v;
  return {{"id", o.id},
          {"dir", o.dir},
          {"experiment", o.experiment},
          {"manipulation", o.manipulation},
          {"group", o.group},
          {"status", o.ok ? "ok" : "failed"},
          {"error", o.error},
          {"fingerprint", o.fingerprint},
          {"steps", o.steps},
          {"summary", summary}};
}

SessionOutcome outcome_from_json(const json& j) {
  SessionOutcome o;
  o.id = j.at("id").get<std::string>();
  o.dir = j.at("dir").get<std::string>();
  o.experiment = j.at("experiment").get<std::string>();
  o.manipulation = j.at("manipulation").get<std::string>();
  o.group = j.value("group", "");  // absent in reports before groups
  o.ok = j.at("status").get<std::string>() == "ok";
  o.error = j.at("error").get<std::string>();
  o.fingerprint = j.at("fingerprint").get<std::string>();
  o.steps = j.at("steps").get<std::vector<std::string>>();
  for (const auto& [k, v] : j.at("summary").items()) o.summary[k] = v;
  return o;
}

SessionOutcome read_outcome(const fs::path& session_report) {
  const fs::path file = session_report / "batch.json";
  const json j = read_json(file);
  try {
    return outcome_from_json(j);
  } catch (const json::exception& e) {
    throw_in_file(file.string(),
                  fmt::format("not a pushlab batch record: {}", e.what()));
  }
}

void write_report_manifest(const fs::path& report,
                           const std::vector<SessionOutcome>& outcomes,
                           const json& about) {
  json j = about;
  json ids = json::array();
  for (const SessionOutcome& o : outcomes) ids.push_back(o.id);
  j["sessions"] = ids;
  write_file_atomic(report / "report.json", j.dump(2) + "\n");
}

std::vector<std::string> read_report_manifest(const fs::path& report) {
  const fs::path file = report / "report.json";
  if (!fs::exists(file)) {
    throw_in_file(file.string(),
                  "missing: not a report written by pushlab batch");
  }
  const json j = read_json(file);
  try {
    return j.at("sessions").get<std::vector<std::string>>();
  } catch (const json::exception& e) {
    throw_at_key(file.string(), "sessions",
                 fmt::format("expected a list of session ids ({})", e.what()));
  }
}

}  // namespace pushlab
