// pushlab merge REPORT... -o OUT: joins the reports of `pushlab batch
// --shard i/n` runs into one, with the summary.csv and index.html one batch
// over all the sessions would have written.

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <map>
#include <memory>

#include "batch.h"
#include "command.h"
#include "pushlab/io/child_process.h"
#include "pushlab/io/dir_lock.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/output_dir.h"
#include "pushlab/io/provenance.h"
#include "usage_error.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

struct MergeArgs {
  std::vector<std::string> reports;
  std::string out;
  CommonOptions common;
};

bool same_dir(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  return fs::exists(a, ec) && fs::exists(b, ec) && fs::equivalent(a, b, ec);
}

int run_merge(const MergeArgs& a) {
  Provenance provenance("merge", command_line());
  const fs::path out(a.out);
  // Read everything before writing anything: a bad shard stops the merge.
  std::map<std::string, std::pair<fs::path, SessionOutcome>> found;
  for (const std::string& r : a.reports) {
    if (!fs::is_directory(r))
      throw UsageError(fmt::format("{}: no such directory", r));
    for (const std::string& id : read_report_manifest(r)) {
      SessionOutcome o = read_outcome(fs::path(r) / id);
      if (o.id != id) {
        throw_at_key((fs::path(r) / id / "batch.json").string(), "id",
                     fmt::format("expected '{}', got '{}'", id, o.id));
      }
      const auto [it, fresh] =
          found.emplace(id, std::make_pair(fs::path(r), o));
      if (!fresh) {
        throw UsageError(fmt::format(
            "session '{}' is in both {} and {}: merge joins disjoint shards",
            id, it->second.first.string(), r));
      }
    }
    provenance.add_input((fs::path(r) / "report.json").string());
  }
  if (fs::exists(out) && !fs::is_directory(out)) {
    throw UsageError(fmt::format("{}: exists and is not a directory", a.out));
  }
  fs::create_directories(out);
  const DirLock lock(out, "pushlab merge");
  std::vector<SessionOutcome> outcomes;
  long failed = 0;
  for (auto& [id, entry] : found) {
    const fs::path from = entry.first / id, to = out / id;
    if (!same_dir(from, to)) {
      fs::remove_all(to);
      fs::copy(from, to, fs::copy_options::recursive);
    }
    failed += !entry.second.ok;
    outcomes.push_back(entry.second);
  }
  // Table 4.2 pairs may come from different shards: compared here again.
  BatchOptions options;
  options.executable = own_executable();
  const std::vector<GroupComparison> comparisons =
      compare_groups(out, outcomes, options);
  write_file_atomic(out / "summary.csv", summary_csv(outcomes));
  write_file_atomic(out / "groups.csv", groups_csv(comparisons));
  write_file_atomic(out / "index.html", index_html(out, outcomes, comparisons,
                                                   "pushlab batch report"));
  write_report_manifest(out, outcomes, {{"merged_from", a.reports}});
  provenance.set_option("reports", a.reports);
  write_file_atomic(out / "provenance.json", provenance.dump());
  std::printf("merge: %zu sessions from %zu reports, %ld failed -> %s\n",
              outcomes.size(), a.reports.size(), failed,
              (out / "index.html").string().c_str());
  return failed > 0 ? 1 : 0;
}

}  // namespace

std::function<int()> setup_merge_command(CLI::App& sub) {
  auto a = std::make_shared<MergeArgs>();
  sub.add_option("reports", a->reports, "Reports of pushlab batch --shard runs")
      ->required();
  sub.add_option("-o,--out", a->out, "Merged report directory")->required();
  add_common_options(sub, a->common);
  return [a] { return run_merge(*a); };
}

}  // namespace pushlab
