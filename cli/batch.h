#pragma once

// Shared by the files of `pushlab batch` and `pushlab merge` (docs/cli.md): the
// sessions of an archive, how one is run, and the report made of them.

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pushlab/io/session_manifest.h"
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

// One step of a session's plan: a pushlab subcommand and its arguments (no
// executable, no -j) with the session's report directory written as
// kReportDir and the session as kSessionDir, so that the plan is the same
// wherever the archive and the report are.
struct BatchStep {
  std::string name;               // the subcommand, as the log shows it
  std::vector<std::string> args;  // after "pushlab"
};
inline constexpr const char* kReportDir = "<report>";
inline constexpr const char* kSessionDir = "<session>";

// Extract, then every analysis the thesis made of the session's experiment
// (README "From thesis figure to output"), with the session's own settings:
// its expected axis and manipulation for rewards, its spring finger through
// extract's tables.
std::vector<BatchStep> plan_for_session(const SessionManifest& manifest);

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
  std::string group;                     // session.yaml's group:, or empty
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

// Table 4.2: an enhanced and a virtual-frame session of one group, compared
// by `pushlab fit --compare` into REPORT/<dir>/.
struct GroupComparison {
  std::string group, enhanced, virtual_frame;  // session ids
  bool ok = false;
  std::string error;                     // why not compared
  std::string dir;                       // below REPORT
  std::map<std::string, double> values;  // groups.csv's number cells
};
// Every group with an enhanced and a virtual-frame session that succeeded
// (each pair of them), and the groups that lack one; REPORT/groups/ made
// anew.
std::vector<GroupComparison> compare_groups(
    const std::filesystem::path& report,
    const std::vector<SessionOutcome>& outcomes, const BatchOptions& options);
const std::vector<std::string>& group_columns();
std::string groups_csv(const std::vector<GroupComparison>& comparisons);

// REPORT/summary.csv and REPORT/index.html over `outcomes` (sorted by id);
// thumbnails of each session's figures are made in REPORT/<id>/thumbs/.
std::string summary_csv(const std::vector<SessionOutcome>& outcomes);
void make_thumbnails(const std::filesystem::path& session_report);
std::string index_html(const std::filesystem::path& report,
                       const std::vector<SessionOutcome>& outcomes,
                       const std::vector<GroupComparison>& comparisons,
                       const std::string& title);

// REPORT/report.json: which sessions this report holds (merge reads it).
void write_report_manifest(const std::filesystem::path& report,
                           const std::vector<SessionOutcome>& outcomes,
                           const nlohmann::json& about);
std::vector<std::string> read_report_manifest(
    const std::filesystem::path& report);

}  // namespace pushlab
