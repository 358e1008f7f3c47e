#pragma once

// Shared by the files of `pushlab batch` and `pushlab merge` (docs/cli.md): the
// sessions of an archive, how one is run, and the report made of them.

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "usage_error.h"

namespace pushlab {

// A session found under one of batch's directories.
struct BatchSession {
  std::string id;   // REPORT/<id>/: its path below the root, '/' -> "__"
  std::string dir;  // the session directory, as found
};

// Every directory with a session.yaml below `roots` (a root may itself be a
// session), sorted by id. Throws UsageError for a missing root, no session
// at all, or two sessions with one id.
std::vector<BatchSession> discover_sessions(
    const std::vector<std::string>& roots);

// "i/n" (1 <= i <= n): the sessions at sorted positions i-1, i-1+n, ...
struct Shard {
  int index = 1, count = 1;
};
Shard parse_shard(const std::string& text);  // throws UsageError
std::vector<BatchSession> shard_sessions(const std::vector<BatchSession>& all,
                                         const Shard& shard);

// The analyses an experiment type calls for after extract (README).
struct SessionPlan {
  bool reward_map = false;
  bool fit = false;
};
SessionPlan plan_for_experiment(const std::string& experiment);

struct BatchOptions {
  std::string executable;  // the pushlab to run each step with
  std::string executable_sha256;
  int step_jobs = 1;  // -j of each step
  bool force = false;
};

// One session's result, kept as REPORT/<id>/batch.json.
struct SessionOutcome {
  std::string id, dir;
  std::string experiment, manipulation;  // empty when unreadable
  bool ok = false;
  bool reused = false;  // unchanged since its last successful run
  std::string error;    // first error line, when failed
  std::string fingerprint;
  std::vector<std::string> steps;  // the commands run, as text
  // summary.csv's cells by column (missing: absent).
  std::map<std::string, nlohmann::json> summary;
  double wall_s = 0;  // not written: provenance only
};

// Runs one session into REPORT/<id>/ (replaced whole when it is run), or
// reuses it when its fingerprint matches the last successful run.
SessionOutcome run_batch_session(const BatchSession& session,
                                 const std::filesystem::path& report,
                                 const BatchOptions& options);

// batch.json <-> SessionOutcome.
nlohmann::json outcome_json(const SessionOutcome& outcome);
SessionOutcome outcome_from_json(const nlohmann::json& j);
// Reads REPORT/<id>/batch.json; throws InputError naming the file.
SessionOutcome read_outcome(const std::filesystem::path& session_report);

// The summary.csv columns (README); summary_row() fills them from a
// session's outputs in REPORT/<id>/.
const std::vector<std::string>& summary_columns();
std::map<std::string, nlohmann::json> summary_row(
    const std::filesystem::path& session_report);

// REPORT/summary.csv and REPORT/index.html over `outcomes` (sorted by id);
// thumbnails of each session's figures are made in REPORT/<id>/thumbs/.
std::string summary_csv(const std::vector<SessionOutcome>& outcomes);
void make_thumbnails(const std::filesystem::path& session_report);
std::string index_html(const std::filesystem::path& report,
                       const std::vector<SessionOutcome>& outcomes,
                       const std::string& title);

// REPORT/report.json: which sessions this report holds (merge reads it).
void write_report_manifest(const std::filesystem::path& report,
                           const std::vector<SessionOutcome>& outcomes,
                           const nlohmann::json& about);
std::vector<std::string> read_report_manifest(
    const std::filesystem::path& report);

}  // namespace pushlab
