// pushlab repeatability EXTRACT_DIR -o OUT: the spread of the push features
// over the repeats of each commanded push (section 4.3, docs/methods.md
// section 7) from extract's pushes.csv, and the repeats' courses from its
// series.csv (Figs. 4.11-4.14), without decoding the video again.

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <memory>

#include "command.h"
#include "extract_dir.h"
#include "pushlab/io/csv_reader.h"
#include "pushlab/io/csv_writer.h"
#include "pushlab/io/finger_table_reader.h"
#include "pushlab/io/output_dir.h"
#include "pushlab/io/provenance.h"
#include "pushlab/io/push_table_reader.h"
#include "repeatability.h"

namespace pushlab {
namespace {

struct RepeatabilityArgs {
  std::string extract_dir, out;
  CommonOptions common;
};

std::string repeatability_csv(
    const std::vector<CommandRepeatability>& commands) {
  CsvWriter w({"theta_deg", "alpha_deg", "distance_mm", "pushes", "feature",
               "n", "mean", "sd", "cv", "ci_low", "ci_high"});
  for (const CommandRepeatability& c : commands) {
    for (const FeatureSpread& f : c.spread) {
      w.cell(c.theta_deg).cell(c.alpha_deg).cell(c.distance_mm);
      w.cell(static_cast<long long>(c.pushes)).cell(f.feature);
      w.cell(static_cast<long long>(f.n)).cell(f.mean).cell(f.sd).cell(f.cv);
      w.cell(f.ci_low).cell(f.ci_high);
      w.end_row();
    }
  }
  return w.text();
}

// The verdict: a line on the table, one per command, and what was not drawn.
std::vector<std::string> verdict_lines(
    const std::string& session, const PushTable& table,
    const std::vector<CommandRepeatability>& commands,
    const std::vector<std::string>& notes) {
  std::vector<std::string> lines;
  long single = 0;
  for (const CommandRepeatability& c : commands) single += c.pushes == 1;
  lines.push_back(
      fmt::format("{}: {} pushes in {} commanded (theta, alpha, "
                  "P_l)",
                  session, table.rows.size(), commands.size()));
  if (single == static_cast<long>(commands.size())) {
    lines.push_back(
        "one repeat only: every command was pushed once, so there is no "
        "spread (sd, CV and interval are empty)");
  }
  for (const CommandRepeatability& c : commands)
    lines.push_back(repeatability_verdict(c));
  lines.insert(lines.end(), notes.begin(), notes.end());
  return lines;
}

// The push-id column of pushes.csv, row by row.
std::vector<long long> push_ids(const CsvTable& csv) {
  const int column = csv.require_column("push_id");
  std::vector<long long> ids;
  for (size_t r = 0; r < csv.rows.size(); ++r)
    ids.push_back(csv.integer(r, column));
  return ids;
}

std::string push_finger_of(const FingerPeakTable& fingers) {
  for (const FingerPeakRow& row : fingers.rows) {
    if (row.role == "push") return row.finger;
  }
  throw_in_file(fingers.file, "no finger with role push");
}

// One figure per command from series.csv; what could not be drawn goes to
// `notes`.
void plot_commands(const RepeatabilityArgs& a, const std::string& session,
                   const CsvTable& csv,
                   const std::vector<CommandRepeatability>& commands,
                   OutputDir& out, Provenance& provenance,
                   std::vector<std::string>& notes) {
  const std::string series_file =
      optional_extract_file(a.extract_dir, "series.csv");
  const std::string fingers_file =
      optional_extract_file(a.extract_dir, "fingers.csv");
  if (series_file.empty() || fingers_file.empty()) {
    notes.push_back(fmt::format(
        "no repeat figures: {} has no {} (an extract from before pushlab "
        "wrote it)",
        a.extract_dir, series_file.empty() ? "series.csv" : "fingers.csv"));
    return;
  }
  provenance.add_input(series_file);
  provenance.add_input(fingers_file);
  const PushSeriesTable series = read_push_series(series_file);
  RepeatCurves curves;
  curves.session = session;
  curves.push_finger = push_finger_of(read_finger_peaks(fingers_file));
  const auto& fingers = series.channels.fingers;
  if (std::find(fingers.begin(), fingers.end(), curves.push_finger) ==
      fingers.end()) {
    throw_in_file(series_file,
                  fmt::format("no {}_pdc column for the push finger of {}",
                              curves.push_finger, fingers_file));
  }
  const std::vector<long long> ids = push_ids(csv);
  for (const CommandRepeatability& c : commands) {
    curves.command = &c;
    curves.repeats.clear();
    for (size_t r : c.rows) {
      const PushCurves* s = series.find(ids[r]);
      if (!s) {
        throw_in_file(
            series_file,
            fmt::format("no rows for push_id {} of pushes.csv", ids[r]));
      }
      curves.repeats.push_back(s);
    }
    plot_repeats(out.path(fmt::format("repeats_{:g}_{:g}_{:g}.png", c.theta_deg,
                                      c.alpha_deg, c.distance_mm))
                     .string(),
                 curves, series.channels);
  }
}

int run_repeatability(const RepeatabilityArgs& a) {
  Provenance provenance("repeatability", command_line());
  const std::string pushes_file =
      required_extract_file(a.extract_dir, "pushes.csv");
  provenance.add_input(pushes_file);
  const CsvTable csv = read_csv(pushes_file);
  const PushTable table = read_push_table(csv);
  if (table.rows.empty())
    throw_in_file(pushes_file, "no pushes: the table has only a header");
  const std::vector<CommandRepeatability> commands =
      compute_repeatability(table);
  const std::string session = table_session_name(table);

  OutputDir out(a.out);
  out.write_text("repeatability.csv", repeatability_csv(commands));
  std::vector<std::string> notes;
  plot_commands(a, session, csv, commands, out, provenance, notes);
  const std::vector<std::string> lines =
      verdict_lines(session, table, commands, notes);
  out.write_text("verdict.txt", fmt::format("{}\n", fmt::join(lines, "\n")));
  out.write_text("provenance.json", provenance.dump());
  out.commit();
  if (!a.common.quiet) {
    for (const std::string& line : lines) fmt::print("{}\n", line);
    fmt::print("-> {}\n", out.dir().string());
  }
  return 0;
}

}  // namespace

std::function<int()> setup_repeatability_command(CLI::App& sub) {
  auto a = std::make_shared<RepeatabilityArgs>();
  sub.add_option("extract_dir", a->extract_dir,
                 "Output directory of pushlab extract (pushes.csv; series.csv "
                 "and fingers.csv for the figures)")
      ->required()
      ->type_name("EXTRACT_DIR");
  sub.add_option("-o,--out", a->out,
                 "Writes OUT/repeatability.csv, OUT/verdict.txt and "
                 "OUT/repeats_<theta>_<alpha>_<P_l>.png")
      ->required();
  add_common_options(sub, a->common);
  return [a] { return run_repeatability(*a); };
}

}  // namespace pushlab
