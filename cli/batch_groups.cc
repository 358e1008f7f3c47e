// Table 4.2 across the sessions of a report: the enhanced and the
// virtual-frame sessions of one `group:` (docs/session-format.md) compared by
// `pushlab fit --compare`, into REPORT/groups/ and REPORT/groups.csv.

#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "batch.h"
#include "pushlab/io/child_process.h"
#include "pushlab/io/csv_reader.h"
#include "pushlab/io/csv_writer.h"
#include "pushlab/io/output_dir.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

constexpr const char* kComparisonParams[] = {"max_rotation_deg",
                                             "position_error_mm", "mm_per_deg"};

// A group name as a folder name: anything but [A-Za-z0-9._-] becomes '_'.
std::string folder_name(const std::string& group) {
  std::string name = group;
  for (char& c : name) {
    const bool plain = std::isalnum(static_cast<unsigned char>(c)) ||
                       c == '.' || c == '_' || c == '-';
    if (!plain) c = '_';
  }
  return name == "." || name == ".." ? "_" + name : name;
}

// The comparison rows of fits.csv in fit's order: the first table's three
// parameters, then the second's.
void read_comparison(const fs::path& fits, GroupComparison& c) {
  const CsvTable t = read_csv(fits.string());
  const int law = t.require_column("law"), param = t.require_column("param");
  const int value = t.require_column("value");
  const int low = t.require_column("ci_low"),
            high = t.require_column("ci_high");
  int table = 0;
  std::map<std::string, int> seen;
  for (size_t r = 0; r < t.rows.size(); ++r) {
    if (t.rows[r][law] != "comparison") continue;
    const std::string& name = t.rows[r][param];
    table = seen[name]++;
    const std::string stem =
        fmt::format("{}_{}", table == 0 ? "enhanced" : "virtual_frame", name);
    if (const auto v = t.optional_number(r, value)) c.values[stem] = *v;
    if (const auto v = t.optional_number(r, low))
      c.values[stem + "_ci_low"] = *v;
    if (const auto v = t.optional_number(r, high)) {
      c.values[stem + "_ci_high"] = *v;
    }
  }
}

GroupComparison compare_pair(const fs::path& report, const std::string& group,
                             const SessionOutcome& enhanced,
                             const SessionOutcome& virtual_frame,
                             const BatchOptions& options) {
  GroupComparison c;
  c.group = group;
  c.enhanced = enhanced.id;
  c.virtual_frame = virtual_frame.id;
  c.dir = (fs::path("groups") / folder_name(group) /
           (enhanced.id + "--" + virtual_frame.id))
              .string();
  const fs::path out = report / c.dir;
  fs::remove_all(out);
  fs::create_directories(out);
  const auto pushes = [&](const SessionOutcome& o) {
    return (report / o.id / "extract" / "pushes.csv").string();
  };
  const std::vector<std::string> argv{options.executable,
                                      "fit",
                                      pushes(enhanced),
                                      "--compare",
                                      pushes(virtual_frame),
                                      "--law",
                                      "comparison",
                                      "-o",
                                      (out / "fit").string(),
                                      "-j",
                                      "1"};
  const ChildResult r = run_child(argv, (out / "log.txt").string());
  if (!r.ok()) {
    c.error =
        fmt::format("pushlab fit --compare failed: see {}/log.txt", c.dir);
    return c;
  }
  read_comparison(out / "fit" / "fits.csv", c);
  c.ok = true;
  return c;
}

}  // namespace

std::vector<GroupComparison> compare_groups(
    const fs::path& report, const std::vector<SessionOutcome>& outcomes,
    const BatchOptions& options) {
  // group -> (enhanced, virtual-frame) sessions that succeeded, by id.
  std::map<std::string, std::pair<std::vector<const SessionOutcome*>,
                                  std::vector<const SessionOutcome*>>>
      groups;
  for (const SessionOutcome& o : outcomes) {
    if (!o.ok || o.group.empty()) continue;
    if (o.experiment == "enhanced") groups[o.group].first.push_back(&o);
    if (o.experiment == "virtual-frame") groups[o.group].second.push_back(&o);
  }
  fs::remove_all(report / "groups");
  std::vector<GroupComparison> comparisons;
  for (const auto& [group, members] : groups) {
    if (members.first.empty() || members.second.empty()) {
      GroupComparison c;
      c.group = group;
      c.error = members.first.empty() ? "no enhanced session in the group"
                                      : "no virtual-frame session in the group";
      if (!members.first.empty()) c.enhanced = members.first.front()->id;
      if (!members.second.empty()) c.virtual_frame = members.second.front()->id;
      comparisons.push_back(c);
      continue;
    }
    // Every enhanced session against every virtual-frame one (one pair in a
    // group as the thesis recorded it).
    for (const SessionOutcome* e : members.first) {
      for (const SessionOutcome* v : members.second) {
        comparisons.push_back(compare_pair(report, group, *e, *v, options));
      }
    }
  }
  return comparisons;
}

const std::vector<std::string>& group_columns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c{"group", "enhanced", "virtual_frame", "status",
                               "error"};
    for (const char* table : {"enhanced", "virtual_frame"}) {
      for (const char* param : kComparisonParams) {
        const std::string stem = fmt::format("{}_{}", table, param);
        c.insert(c.end(), {stem, stem + "_ci_low", stem + "_ci_high"});
      }
    }
    c.push_back("dir");
    return c;
  }();
  return columns;
}

std::string groups_csv(const std::vector<GroupComparison>& comparisons) {
  CsvWriter csv(group_columns());
  for (const GroupComparison& c : comparisons) {
    for (const std::string& column : group_columns()) {
      if (column == "group") {
        csv.cell(c.group);
      } else if (column == "enhanced") {
        csv.cell(c.enhanced);
      } else if (column == "virtual_frame") {
        csv.cell(c.virtual_frame);
      } else if (column == "status") {
        csv.cell(std::string(c.ok ? "ok" : "not compared"));
      } else if (column == "error") {
        csv.cell(c.error);
      } else if (column == "dir") {
        csv.cell(c.ok ? c.dir : "");
      } else {
        const auto it = c.values.find(column);
        csv.cell(it == c.values.end() ? std::optional<double>()
                                      : std::optional<double>(it->second));
      }
    }
    csv.end_row();
  }
  return csv.text();
}

}  // namespace pushlab
