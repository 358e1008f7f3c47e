// pushlab batch DIR... -o REPORT: every session of an archive through
// extract and the analyses its experiment calls for, into one report
// (docs/cli.md "pushlab batch"). Sessions run in parallel as child pushlabs; a
// failing session is reported and skipped, the exit code is then 1.

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <thread>

#include "batch.h"
#include "command.h"
#include "pushlab/io/child_process.h"
#include "pushlab/io/dir_lock.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/output_dir.h"
#include "pushlab/io/progress.h"
#include "pushlab/io/provenance.h"
#include "pushlab/io/sha256.h"
#include "usage_error.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

struct BatchArgs {
  std::vector<std::string> dirs;
  std::string out;
  std::string shard;
  bool force = false;
  CommonOptions common;
};

int run_batch(const BatchArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  Provenance provenance("batch", command_line());
  const Shard shard = a.shard.empty() ? Shard{} : parse_shard(a.shard);
  const std::vector<BatchSession> all = discover_sessions(a.dirs);
  const std::vector<BatchSession> sessions = shard_sessions(all, shard);

  BatchOptions options;
  options.executable = own_executable();
  if (options.executable.empty()) {
    throw UsageError("cannot find the pushlab executable (/proc/self/exe)");
  }
  options.executable_sha256 = digest_file(options.executable).sha256;
  options.force = a.force;
  // -j is shared out: as many sessions at once as there are jobs, each
  // step with what is left (so 2 jobs and 5 sessions: 2 x 1).
  const int jobs = resolved_jobs(a.common);
  const int concurrent =
      std::max(1, std::min<int>(jobs, static_cast<int>(sessions.size())));
  options.step_jobs = std::max(1, jobs / concurrent);

  const fs::path report(a.out);
  if (fs::exists(report) && !fs::is_directory(report)) {
    throw UsageError(fmt::format("{}: exists and is not a directory", a.out));
  }
  fs::create_directories(report);
  // Two batches into one report would interleave their sessions.
  const DirLock lock(report, "pushlab batch");
  if (!a.common.quiet) {
    spdlog::info("batch: {} of {} sessions{} -> {} ({} at a time, -j {} each)",
                 sessions.size(), all.size(),
                 a.shard.empty() ? "" : fmt::format(" (shard {})", a.shard),
                 a.out, concurrent, options.step_jobs);
  }

  std::vector<SessionOutcome> outcomes(sessions.size());
  std::atomic<size_t> next{0};
  std::mutex mutex;
  long done = 0;
  Progress progress("sessions", static_cast<long>(sessions.size()),
                    !a.common.quiet);
  const auto worker = [&] {
    for (size_t k = next++; k < sessions.size(); k = next++) {
      SessionOutcome o;
      try {
        o = run_batch_session(sessions[k], report, options);
      } catch (const std::exception& e) {
        // The report itself could not be written (disk full, permissions).
        o.id = sessions[k].id;
        o.dir = sessions[k].dir;
        o.error = fmt::format("{}: {}", (report / o.id).string(), e.what());
      }
      const std::lock_guard<std::mutex> lock(mutex);
      const std::string line =
          o.reused ? fmt::format("unchanged  {}", o.id)
          : o.ok   ? fmt::format("ok         {} ({:.1f} s)", o.id, o.wall_s)
                   : fmt::format("FAILED     {}: {}", o.id, o.error);
      if (!a.common.quiet) progress.message(line);
      outcomes[k] = std::move(o);
      progress.update(++done);
    }
  };
  std::vector<std::thread> threads;
  for (int t = 0; t < concurrent; ++t) threads.emplace_back(worker);
  for (std::thread& t : threads) t.join();
  progress.finish();

  long failed = 0, reused = 0;
  nlohmann::json timing = nlohmann::json::object();
  for (const SessionOutcome& o : outcomes) {
    failed += !o.ok;
    reused += o.reused;
    timing[o.id] =
        o.reused ? nlohmann::json("unchanged") : nlohmann::json(o.wall_s);
  }
  const std::vector<GroupComparison> comparisons =
      compare_groups(report, outcomes, options);
  write_file_atomic(report / "summary.csv", summary_csv(outcomes));
  write_file_atomic(report / "groups.csv", groups_csv(comparisons));
  write_file_atomic(
      report / "index.html",
      index_html(report, outcomes, comparisons, "pushlab batch report"));
  write_report_manifest(report, outcomes,
                        {{"shard", a.shard.empty() ? "1/1" : a.shard},
                         {"sessions_found", all.size()}});
  provenance.set_option("dirs", a.dirs);
  provenance.set_option("shard", a.shard.empty() ? "1/1" : a.shard);
  provenance.set_option("force", a.force);
  provenance.set_extra("session_wall_time_s", timing);
  write_file_atomic(report / "provenance.json", provenance.dump());

  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  std::printf(
      "batch: %zu sessions, %ld ok (%ld unchanged), %ld failed in %.1f s -> "
      "%s\n",
      outcomes.size(), static_cast<long>(outcomes.size()) - failed, reused,
      failed, wall, (report / "index.html").string().c_str());
  return failed > 0 ? 1 : 0;
}

}  // namespace

std::function<int()> setup_batch_command(CLI::App& sub) {
  auto a = std::make_shared<BatchArgs>();
  sub.add_option("dirs", a->dirs,
                 "Directories to search for sessions (a directory with "
                 "session.yaml), or sessions")
      ->required();
  sub.add_option("-o,--out", a->out, "Report directory")->required();
  sub.add_option("--shard", a->shard,
                 "i/n: only the sessions at sorted positions i, i+n, ... "
                 "(1-based; for job arrays, joined by pushlab merge)");
  sub.add_flag("--force", a->force,
               "Recompute sessions unchanged since their last successful run");
  add_common_options(sub, a->common);
  return [a] { return run_batch(*a); };
}

}  // namespace pushlab
