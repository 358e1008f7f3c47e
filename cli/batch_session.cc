// One session of `pushlab batch`: extract, then the analyses its experiment
// type calls for, each run as a child pushlab with its output in the
// session's log, so that one session's failure (or crash) cannot take the
// others down. A session whose inputs, plan and pushlab are unchanged since
// its last successful run is reused, not recomputed.

#include <fmt/format.h>

#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>

#include "batch.h"
#include "extract.h"
#include "pushlab/io/child_process.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/output_dir.h"
#include "pushlab/io/session.h"
#include "pushlab/io/sha256.h"
#include "pushlab/version.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

void append_log(const fs::path& log, const std::string& text) {
  std::ofstream(log, std::ios::app) << text;
}

// The child's own message ("pushlab: error: FILE:LINE: ..."), else how it
// ended.
std::string step_error(const fs::path& log, const std::string& step,
                       const ChildResult& r) {
  std::ifstream in(log);
  std::string line, last;
  const std::string prefix = "pushlab: error: ";
  while (std::getline(in, line)) {
    if (line.rfind(prefix, 0) == 0) last = line.substr(prefix.size());
  }
  if (!last.empty()) return last;
  if (!r.error.empty()) return fmt::format("{}: {}", step, r.error);
  if (r.signal != 0) {
    const char* name = ::sigdescr_np(r.signal);
    return fmt::format("{} was ended by signal {} ({})", step, r.signal,
                       name ? name : "unknown");
  }
  return fmt::format("{} exited with code {}", step, r.exit_code);
}

// The key of "unchanged": pushlab itself, the plan, and every input file's
// path below the session, size and SHA-256.
std::string fingerprint(const Session& s, const std::vector<BatchStep>& plan,
                        const BatchOptions& options) {
  nlohmann::json key;
  key["pushlab"] = {{"version", kVersion},
                    {"executable_sha256", options.executable_sha256}};
  nlohmann::json steps = nlohmann::json::array();
  for (const BatchStep& step : plan) steps.push_back(step.args);
  key["plan"] = steps;
  nlohmann::json inputs = nlohmann::json::array();
  for (const std::string& f : session_inputs(s)) {
    const FileDigest d = digest_file(f);
    inputs.push_back(
        {fs::path(f).lexically_relative(s.dir).string(), d.size, d.sha256});
  }
  key["inputs"] = inputs;
  return sha256_hex(key.dump());
}

// The step's command line for this session and report: the markers
// replaced, the executable first and the step's share of -j last.
std::vector<std::string> step_argv(const BatchStep& step,
                                   const std::string& session_dir,
                                   const fs::path& out,
                                   const BatchOptions& options) {
  std::vector<std::string> argv{options.executable};
  const std::string report_marker = kReportDir;
  for (const std::string& arg : step.args) {
    if (arg == kSessionDir) {
      argv.push_back(session_dir);
    } else if (arg.rfind(report_marker, 0) == 0) {
      argv.push_back(out.string() + arg.substr(report_marker.size()));
    } else {
      argv.push_back(arg);
    }
  }
  argv.insert(argv.end(), {"-j", std::to_string(options.step_jobs)});
  return argv;
}

}  // namespace

SessionOutcome run_batch_session(const BatchSession& session,
                                 const fs::path& report,
                                 const BatchOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  SessionOutcome outcome;
  outcome.id = session.id;
  outcome.dir = session.dir;
  const fs::path out = report / session.id;
  const fs::path log = out / "log.txt";
  const auto finish = [&] {
    outcome.summary = summary_row(out);
    make_thumbnails(out);
    write_file_atomic(out / "batch.json", outcome_json(outcome).dump(2) + "\n");
    outcome.wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    return outcome;
  };

  // Read the session once here: its experiment picks the plan, and its
  // files make the fingerprint. Bad input fails the session, not the batch.
  Session s;
  try {
    SessionOpenOptions open;
    open.scan_video = false;
    open.biotac_margins_s = {0.0, 0.0};  // the manifest and files suffice
    s = open_session(session.dir, open);
    outcome.experiment = s.manifest.experiment;
    outcome.manipulation = s.manifest.manipulation;
    outcome.group = s.manifest.group.value_or("");
  } catch (const std::exception& e) {
    fs::remove_all(out);
    fs::create_directories(out);
    outcome.error = e.what();
    append_log(log, fmt::format("pushlab batch: {}\npushlab: error: {}\n",
                                session.dir, outcome.error));
    return finish();
  }
  const std::vector<BatchStep> plan = plan_for_session(s.manifest);
  outcome.fingerprint = fingerprint(s, plan, options);

  if (!options.force && fs::exists(out / "batch.json")) {
    try {
      SessionOutcome last = read_outcome(out);
      if (last.ok && last.fingerprint == outcome.fingerprint &&
          last.id == outcome.id) {
        last.reused = true;
        last.dir = session.dir;
        return last;
      }
    } catch (const InputError&) {
      // An unreadable record is no record: run again.
    }
  }

  fs::remove_all(out);
  fs::create_directories(out);
  for (const BatchStep& step : plan) {
    const std::vector<std::string> argv =
        step_argv(step, session.dir, out, options);
    std::string text = "pushlab";
    for (size_t k = 1; k < argv.size(); ++k) text += " " + argv[k];
    outcome.steps.push_back(text);
    append_log(log, "$ " + text + "\n");
    const ChildResult r = run_child(argv, log.string());
    if (!r.ok()) {
      outcome.error = step_error(log, "pushlab " + step.name, r);
      return finish();
    }
  }
  outcome.ok = true;
  return finish();
}

}  // namespace pushlab
