// pushlab robustness EXTRACT_DIR -o OUT: disturbances of the grasp and of
// the pushes (section 4.7, docs/methods.md section 8) found in extract's
// signals.csv and series.csv, without decoding the video again: when, which
// fingers felt it, how far the object turned, how long it took to recover,
// what was left and whether the grasp held.

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include "command.h"
#include "extract_dir.h"
#include "pushlab/features/disturbance_segments.h"
#include "pushlab/io/csv_writer.h"
#include "pushlab/io/finger_table_reader.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/output_dir.h"
#include "pushlab/io/provenance.h"
#include "pushlab/io/push_table_reader.h"
#include "pushlab/stats/robust.h"
#include "robustness.h"

namespace pushlab {
namespace {

struct RobustnessArgs {
  std::string extract_dir, out;
  CommonOptions common;
};

// Each finger's role in fingers.csv (other for a finger it lacks); a
// finger whose role changes between pushes is an error naming the line.
std::vector<std::string> finger_roles(const SeriesChannels& channels,
                                      const FingerPeakTable& table) {
  std::vector<std::string> roles(channels.fingers.size(), "");
  std::vector<long> lines(channels.fingers.size(), 0);
  for (const FingerPeakRow& row : table.rows) {
    const auto it =
        std::find(channels.fingers.begin(), channels.fingers.end(), row.finger);
    if (it == channels.fingers.end()) continue;
    const size_t f = static_cast<size_t>(it - channels.fingers.begin());
    if (roles[f].empty()) {
      roles[f] = row.role;
      lines[f] = row.line;
    } else if (roles[f] != row.role) {
      throw_at_line(table.file, row.line,
                    fmt::format("finger {} has role '{}' here and '{}' on "
                                "line {}; expected one role per finger",
                                row.finger, row.role, roles[f], lines[f]));
    }
  }
  for (std::string& role : roles) {
    if (role.empty()) role = "other";
  }
  return roles;
}

// The push finger, the spring finger, then the fingers pressed hardest in
// the pushes (median |pdc_peak|): the three in contact, in channel order.
std::vector<size_t> drawn_fingers(const SeriesChannels& channels,
                                  const std::vector<std::string>& roles,
                                  const FingerPeakTable& table) {
  std::vector<std::pair<double, size_t>> ranked;
  for (size_t f = 0; f < channels.fingers.size(); ++f) {
    std::vector<double> peaks;
    for (const FingerPeakRow& row : table.rows) {
      if (row.finger == channels.fingers[f] && row.pdc_peak)
        peaks.push_back(std::fabs(*row.pdc_peak));
    }
    const double rank = roles[f] == "push"     ? 2e300
                        : roles[f] == "spring" ? 1e300
                                               : median(peaks).value_or(0);
    ranked.push_back({-rank, f});
  }
  std::stable_sort(ranked.begin(), ranked.end());
  std::vector<size_t> out;
  for (size_t i = 0; i < ranked.size() && i < 3; ++i)
    out.push_back(ranked[i].second);
  std::sort(out.begin(), out.end());
  return out;
}

std::string disturbances_csv(const SeriesChannels& channels,
                             const DisturbanceReport& report) {
  std::vector<std::string> header{"t",
                                  "kind",
                                  "push_id",
                                  "fingers",
                                  "strength",
                                  "t_end",
                                  "peak_attitude_deg",
                                  "peak_yaw_deg",
                                  "peak_pitch_deg",
                                  "peak_roll_deg",
                                  "recovery_s",
                                  "offset_attitude_deg",
                                  "offset_yaw_deg",
                                  "offset_pitch_deg",
                                  "offset_roll_deg"};
  for (const std::string& f : channels.fingers)
    header.push_back(f + "_pdc_peak");
  for (const std::string& f : channels.fingers)
    header.push_back(f + "_pdc_offset");
  header.push_back("held");
  CsvWriter w(header);
  const size_t a = channels.attitude;
  for (const Disturbance& d : report.disturbances) {
    w.cell(d.t).cell(d.push_id ? "push" : "grasp");
    if (d.push_id) {
      w.cell(*d.push_id);
    } else {
      w.cell(std::string());
    }
    w.cell(fmt::format("{}", fmt::join(d.fingers, " "))).cell(d.strength);
    w.cell(d.t_end);
    w.cell(d.peak_attitude_deg).cell(d.peak[a]).cell(d.peak[a + 1]);
    w.cell(d.peak[a + 2]).cell(d.recovery_s).cell(d.offset_attitude_deg);
    w.cell(d.offset[a]).cell(d.offset[a + 1]).cell(d.offset[a + 2]);
    for (size_t f = 0; f < channels.fingers.size(); ++f) w.cell(d.peak[f]);
    for (size_t f = 0; f < channels.fingers.size(); ++f) w.cell(d.offset[f]);
    if (d.held) {
      w.cell(*d.held ? 1LL : 0LL);
    } else {
      w.cell(std::string());
    }
    w.end_row();
  }
  return w.text();
}

std::string thresholds_csv(const DisturbanceReport& report) {
  CsvWriter w({"channel", "n", "rate_sd", "threshold", "level_sd",
               "phase_rate_sd_max"});
  for (const ChannelNoise& c : report.noise) {
    w.cell(c.channel).cell(static_cast<long long>(c.n)).cell(c.rate_sd);
    w.cell(c.threshold).cell(c.level_sd).cell(c.phase_rate_sd_max);
    w.end_row();
  }
  return w.text();
}

std::string number(const std::optional<double>& v, const char* unit) {
  return v ? fmt::format("{:.3g} {}", *v, unit) : "unknown";
}

std::string describe(const Disturbance& d, size_t index) {
  const std::string where =
      d.push_id ? fmt::format("push {}", *d.push_id) : "grasp, no push";
  return fmt::format(
      "disturbance {} at t = {:.2f} s ({}): felt by {}; peak attitude "
      "deviation {}, recovery {}, offset {}, grasp {}",
      index, d.t, where,
      d.fingers.empty() ? "no finger"
                        : fmt::format("{}", fmt::join(d.fingers, ", ")),
      number(d.peak_attitude_deg, "deg"),
      d.recovery_s ? fmt::format("{:.2f} s", *d.recovery_s)
                   : "not within the segment",
      number(d.offset_attitude_deg, "deg"),
      !d.held ? "unknown" : (*d.held ? "held" : "did not hold"));
}

// Push windows end where series.csv ends minus its 2 s (docs/cli.md).
double window_end(const PushSeriesTable& series) {
  for (const PushCurves& p : series.pushes) {
    if (!p.series.grid.empty())
      return p.series.time(p.series.grid.size() - 1) - 2.0;
  }
  return 7.0;
}

int run_robustness(const RobustnessArgs& a) {
  Provenance provenance("robustness", command_line());
  std::map<std::string, std::string> files;
  for (const char* name :
       {"pushes.csv", "signals.csv", "series.csv", "fingers.csv"}) {
    files[name] = required_extract_file(a.extract_dir, name);
    provenance.add_input(files[name]);
  }
  const PushLog pushes = read_push_log(files["pushes.csv"]);
  const SignalTable signals = read_signal_table(files["signals.csv"]);
  const PushSeriesTable series = read_push_series(files["series.csv"]);
  const FingerPeakTable fingers = read_finger_peaks(files["fingers.csv"]);
  const std::vector<ResidualSegment> segments =
      disturbance_segments(pushes, series, signals);
  RobustnessContext context;
  context.roles = finger_roles(signals.channels, fingers);
  const DisturbanceReport report =
      find_disturbances(signals.channels, context.roles, segments);
  context.session = table_session_name(read_push_table(files["pushes.csv"]));
  context.signals = &signals;
  context.pushes = &pushes;
  context.window_end_s = window_end(series);
  context.fingers = drawn_fingers(signals.channels, context.roles, fingers);

  for (const SuddenChange& c : report.attitude_only)
    spdlog::debug("attitude only: t = {:.2f} s, {} rate {:.3g}/s over {:.2f} s",
                  c.t, c.channel, c.rate, c.duration_s);
  OutputDir out(a.out);
  out.write_text("disturbances.csv",
                 disturbances_csv(signals.channels, report));
  out.write_text("thresholds.csv", thresholds_csv(report));
  plot_robustness_overview(out.path("robustness.png").string(), context,
                           report);
  for (size_t i = 0; i < report.disturbances.size(); ++i) {
    const Disturbance& d = report.disturbances[i];
    plot_disturbance(
        out.path(fmt::format("disturbance_{}.png", i + 1)).string(), context,
        segments[d.segment], d, i + 1);
  }
  out.write_text("provenance.json", provenance.dump());
  out.commit();
  if (!a.common.quiet) {
    if (report.disturbances.empty())
      fmt::print("no disturbance found in {} (thresholds: {})\n", a.extract_dir,
                 out.dir().string() + "/thresholds.csv");
    for (size_t i = 0; i < report.disturbances.size(); ++i)
      fmt::print("{}\n", describe(report.disturbances[i], i + 1));
    if (!report.attitude_only.empty())
      fmt::print(
          "{} sudden attitude changes no finger felt, not taken as "
          "disturbances (tracking; -v lists them)\n",
          report.attitude_only.size());
    fmt::print("-> {}\n", out.dir().string());
  }
  return 0;
}

}  // namespace

std::function<int()> setup_robustness_command(CLI::App& sub) {
  auto a = std::make_shared<RobustnessArgs>();
  sub.add_option("extract_dir", a->extract_dir,
                 "Output directory of pushlab extract (pushes.csv, "
                 "signals.csv, series.csv, fingers.csv)")
      ->required()
      ->type_name("EXTRACT_DIR");
  sub.add_option("-o,--out", a->out,
                 "Writes OUT/disturbances.csv, OUT/thresholds.csv, "
                 "OUT/robustness.png and OUT/disturbance_<i>.png")
      ->required();
  add_common_options(sub, a->common);
  return [a] { return run_robustness(*a); };
}

}  // namespace pushlab
