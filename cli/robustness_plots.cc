#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "pushlab/report/plot.h"
#include "pushlab/report/time_axis.h"
#include "robustness.h"

namespace pushlab {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
const Color kWindow{120, 120, 120, 0.13};
const Color kDisturbance{214, 39, 40, 0.22};
const Color kOnset{214, 39, 40, 0.9};
const Color kMeasured{31, 119, 180, 1.0};
const Color kExpected{0, 0, 0, 0.75};
const char* kAngleNames[3] = {"yaw", "pitch", "roll"};

std::string finger_name(const std::string& finger, const std::string& role) {
  const char* what = role == "push"     ? "push finger"
                     : role == "spring" ? "spring support"
                                        : "support";
  return fmt::format("{} ({})", finger, what);
}

std::vector<double> values(const GridCurve& curve, size_t from, size_t to) {
  std::vector<double> out;
  for (size_t k = from; k < to; ++k) out.push_back(curve[k].value_or(kNan));
  return out;
}

std::string summary_line(const Disturbance& d) {
  return fmt::format(
      "felt by {}; peak attitude deviation {}; {}; offset {}; {}",
      d.fingers.empty() ? "no finger"
                        : fmt::format("{}", fmt::join(d.fingers, ", ")),
      d.peak_attitude_deg ? fmt::format("{:.2f}°", *d.peak_attitude_deg)
                          : "unknown",
      d.recovery_s ? fmt::format("recovered after {:.2f} s", *d.recovery_s)
                   : "not recovered within the segment",
      d.offset_attitude_deg ? fmt::format("{:.2f}°", *d.offset_attitude_deg)
                            : "unknown",
      !d.held ? "grasp held: unknown"
              : (*d.held ? "grasp held" : "grasp did not hold"));
}

// The disturbances as shaded spans from onset to recovery (or to the last
// sudden change) and onset lines.
void mark(const DisturbanceReport& report, Panel& panel) {
  for (const Disturbance& d : report.disturbances) {
    const double end = d.recovery_s ? d.t + *d.recovery_s : d.t_end;
    panel.spans.push_back(
        {d.t, std::max(end, d.t + 0.05), kDisturbance, "disturbance"});
    panel.lines.push_back({d.t, true, kOnset, 1, ""});
  }
}

// Each disturbance's number (as in disturbances.csv) above its onset.
void number_disturbances(const DisturbanceReport& report, Panel& panel) {
  double top = -std::numeric_limits<double>::infinity(), bottom = -top;
  for (const Series& s : panel.series) {
    for (double y : s.y) {
      if (!std::isfinite(y)) continue;
      top = std::max(top, y);
      bottom = std::min(bottom, y);
    }
  }
  if (!(top >= bottom)) return;
  const double margin = 0.12 * std::max(top - bottom, 1.0);
  panel.y_range = std::make_pair(bottom - 0.05 * margin, top + margin);
  for (size_t i = 0; i < report.disturbances.size(); ++i) {
    panel.labels.push_back({report.disturbances[i].t, top + 0.45 * margin,
                            std::to_string(i + 1), kOnset, 1.0, -0.3});
  }
}

}  // namespace

void plot_robustness_overview(const std::string& png_path,
                              const RobustnessContext& c,
                              const DisturbanceReport& report) {
  const SignalTable& s = *c.signals;
  const size_t n = s.series.grid.size();
  std::vector<double> t;
  for (size_t k = 0; k < n; ++k) t.push_back(s.series.time(k));
  const int rows = static_cast<int>(c.fingers.size()) + 1;
  Figure fig(png_path, 1500, 300 * rows + 150, rows, 1);
  long grasp = 0;
  for (const Disturbance& d : report.disturbances) grasp += !d.push_id;
  fig.set_title(
      fmt::format("{} — {} disturbance{} found", c.session,
                  report.disturbances.size(),
                  report.disturbances.size() == 1 ? "" : "s"),
      fmt::format("{} during the grasp, {} during pushes; thresholds from the "
                  "session's own noise (thresholds.csv)",
                  grasp, report.disturbances.size() - grasp));
  std::vector<Span> windows;
  for (const PushCommand& p : c.pushes->pushes)
    windows.push_back(
        {p.t_start, p.t_start + c.window_end_s, kWindow, "push window"});
  const auto x_range =
      n ? std::make_pair(t.front(), t.back()) : std::make_pair(0.0, 1.0);
  const SessionTimeAxis axis = session_time_axis(x_range.first);
  for (size_t i = 0; i < c.fingers.size(); ++i) {
    const size_t f = c.fingers[i];
    Panel p;
    p.title =
        fmt::format("{} P_DC", finger_name(s.channels.fingers[f], c.roles[f]));
    p.y_label = "P_DC (counts)";
    p.spans = windows;
    p.series.push_back(line_series(t, values(s.series.values[f], 0, n),
                                   s.channels.fingers[f] + " P_DC",
                                   palette_color(static_cast<int>(i)), 1.2));
    mark(report, p);
    if (i == 0) number_disturbances(report, p);
    p.x_range = x_range;
    p.show_x_labels = false;
    p.legend = LegendPlace::kOutsideRight;
    place_on_time_axis(p, axis);
    fig.draw(static_cast<int>(i), p);
  }
  Panel att;
  att.title =
      "object attitude relative to the first second (Tait–Bryan z-y'-x'')";
  att.x_label = axis.label;
  att.y_label = "angle (deg)";
  att.spans = windows;
  for (size_t a = 0; a < 3; ++a) {
    att.series.push_back(line_series(
        t, values(s.series.values[s.channels.attitude + a], 0, n),
        kAngleNames[a], palette_color(static_cast<int>(a) + 4), 1.2));
  }
  mark(report, att);
  att.x_range = x_range;
  att.legend = LegendPlace::kOutsideRight;
  place_on_time_axis(att, axis);
  fig.draw(rows - 1, att);
  fig.finish();  // throws OutputError where the destructor would not
}

void plot_disturbance(const std::string& png_path, const RobustnessContext& c,
                      const ResidualSegment& segment, const Disturbance& d,
                      size_t index) {
  const SeriesChannels& channels = c.signals->channels;
  const double until = std::max(d.t_end, d.t + d.recovery_s.value_or(0));
  size_t from = 0, to = segment.measured.grid.size();
  while (from < to && segment.time(from) < d.t - 2.0) ++from;
  while (to > from && segment.time(to - 1) > until + 2.0) --to;
  std::vector<double> t;
  for (size_t k = from; k < to; ++k) t.push_back(segment.time(k));
  const bool flat = segment.expected.empty();
  // The overview's origin: one session gives one axis in every figure.
  const GridSeries& session_grid = c.signals->series;
  const SessionTimeAxis axis =
      session_time_axis(session_grid.grid.empty() ? 0.0 : session_grid.time(0));
  Figure fig(png_path, 1500, 1050, 3, 2);
  fig.set_title(
      fmt::format("{} — disturbance {} at t = {:.2f} s ({})", c.session, index,
                  d.t,
                  d.push_id ? fmt::format("during push {}", *d.push_id)
                            : std::string("during the grasp, no push")),
      summary_line(d) + (flat ? ""
                              : "\nP_DC zeroed at the push's baseline, "
                                "attitude relative to its reference pose"));
  auto panel = [&](size_t channel, const std::string& title,
                   const std::string& y_label, bool bottom) {
    Panel p;
    p.title = title;
    p.y_label = y_label;
    if (bottom) p.x_label = axis.label;
    p.series.push_back(
        line_series(t, values(segment.measured.values[channel], from, to),
                    "measured", kMeasured, 1.5));
    if (!flat) {
      p.series.push_back(
          line_series(t, values(segment.expected[channel], from, to),
                      segment.repeats.empty() ? "expected (smooth fit)"
                                              : "expected (repeats' median)",
                      kExpected, 1.3, 2));
    } else if (d.pre[channel]) {
      p.lines.push_back({*d.pre[channel], false, kExpected, 2, "level before"});
    }
    const double end = d.recovery_s ? d.t + *d.recovery_s : d.t_end;
    p.spans.push_back(
        {d.t, std::max(end, d.t + 0.05), kDisturbance,
         d.recovery_s ? "onset to recovery" : "onset to last sudden change"});
    p.lines.push_back(
        {d.t, true, kOnset, 1,
         fmt::format("onset {:.2f} s", d.t - axis.origin)});  // as the axis
    if (!t.empty()) p.x_range = std::make_pair(t.front(), t.back());
    p.legend = bottom ? LegendPlace::kBelow : LegendPlace::kNone;
    place_on_time_axis(p, axis);
    return p;
  };
  const std::string pdc_label = flat ? "P_DC (counts)" : "ΔP_DC (counts)";
  for (size_t i = 0; i < 3 && i < c.fingers.size(); ++i) {
    const size_t f = c.fingers[i];
    fig.draw(static_cast<int>(2 * i),
             panel(f,
                   fmt::format("({}) {} P_DC", static_cast<char>('a' + i),
                               finger_name(channels.fingers[f], c.roles[f])),
                   pdc_label, i + 1 == std::min<size_t>(3, c.fingers.size())));
  }
  for (size_t a = 0; a < 3; ++a) {
    fig.draw(static_cast<int>(2 * a + 1),
             panel(channels.attitude + a,
                   fmt::format("({}) {}", static_cast<char>('d' + a),
                               kAngleNames[a]),
                   fmt::format("{} (deg)", kAngleNames[a]), a == 2));
  }
  fig.finish();  // throws OutputError where the destructor would not
}

}  // namespace pushlab
