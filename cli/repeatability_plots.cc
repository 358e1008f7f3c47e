#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "pushlab/report/plot.h"
#include "pushlab/stats/pointwise.h"
#include "repeatability.h"

namespace pushlab {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
const Color kMean{0, 0, 0, 1.0};
const Color kBand{90, 90, 90, 0.25};

// Every repeat's channel on one grid spanning all of them.
std::vector<GridCurve> on_common_grid(
    const std::vector<const PushCurves*>& repeats, size_t channel,
    std::vector<double>& t) {
  long from = std::numeric_limits<long>::max(),
       to = std::numeric_limits<long>::min();
  for (const PushCurves* p : repeats) {
    if (p->series.grid.empty()) continue;
    from = std::min(from, p->series.grid.front());
    to = std::max(to, p->series.grid.back());
  }
  t.clear();
  std::vector<GridCurve> curves;
  if (from > to) return curves;
  for (long k = from; k <= to; ++k)
    t.push_back(static_cast<double>(k) / kSeriesRate);
  for (const PushCurves* p : repeats) {
    GridCurve c(t.size());
    for (size_t i = 0; i < p->series.grid.size(); ++i)
      c[p->series.grid[i] - from] = p->series.values[channel][i];
    curves.push_back(std::move(c));
  }
  return curves;
}

std::vector<double> values(const GridCurve& curve) {
  std::vector<double> out;
  for (const auto& v : curve) out.push_back(v.value_or(kNan));
  return out;
}

// mean +- sd as polygons, one per stretch where the sd exists.
std::vector<Polygon> band_polygons(const std::vector<double>& t,
                                   const PointwiseSummary& s) {
  std::vector<Polygon> out;
  size_t k = 0;
  while (k < t.size()) {
    if (!s.sd[k]) {
      ++k;
      continue;
    }
    size_t end = k;
    while (end < t.size() && s.sd[end]) ++end;
    Polygon p;
    for (size_t i = k; i < end; ++i) {
      p.x.push_back(t[i]);
      p.y.push_back(*s.mean[i] + *s.sd[i]);
    }
    for (size_t i = end; i-- > k;) {
      p.x.push_back(t[i]);
      p.y.push_back(*s.mean[i] - *s.sd[i]);
    }
    p.fill = kBand;
    out.push_back(std::move(p));
    k = end;
  }
  return out;
}

// The y range of the repeats and the band, with a margin.
std::pair<double, double> y_range(const std::vector<GridCurve>& curves,
                                  const PointwiseSummary& s) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  auto take = [&](double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  };
  for (const GridCurve& c : curves)
    for (const auto& v : c)
      if (v) take(*v);
  for (size_t k = 0; k < s.sd.size(); ++k) {
    if (!s.sd[k]) continue;
    take(*s.mean[k] - *s.sd[k]);
    take(*s.mean[k] + *s.sd[k]);
  }
  if (!(hi >= lo)) return {-1, 1};
  const double pad = std::max(0.05 * (hi - lo), 1e-3);
  return {lo - pad, hi + pad};
}

// `legend`: this panel names the repeats; `bottom`: it carries the time
// axis.
Panel repeats_panel(const RepeatCurves& curves, size_t channel,
                    const std::string& title, const std::string& y_label,
                    bool legend, bool bottom) {
  std::vector<double> t;
  const std::vector<GridCurve> repeats =
      on_common_grid(curves.repeats, channel, t);
  const PointwiseSummary s = summarize_pointwise(repeats);
  Panel p;
  p.title = title;
  if (bottom) p.x_label = "t − t_start (s)";
  p.show_x_labels = bottom;
  p.y_label = y_label;
  p.legend = LegendPlace::kOutsideRight;
  p.polygons = band_polygons(t, s);
  for (size_t i = 0; i < repeats.size(); ++i) {
    p.series.push_back(line_series(
        t, values(repeats[i]),
        legend ? fmt::format("push {}", curves.repeats[i]->push_id) : "",
        with_alpha(palette_color(static_cast<int>(i)), 0.8), 1.0));
  }
  p.series.push_back(line_series(
      t, values(s.mean),
      legend ? fmt::format("mean of {}", repeats.size()) : "", kMean, 2.4));
  if (!t.empty()) p.x_range = std::make_pair(t.front(), t.back());
  p.y_range = y_range(repeats, s);
  // A legend entry for the band (a span of no width draws nothing).
  if (legend) p.spans.push_back({0, 0, kBand, "mean ± 1 sd"});
  p.lines.push_back({0.0, true, {0, 0, 0, 0.5}, 2, ""});
  return p;
}

// "pk1 CV 2.1 %, pk4 CV 40 %, δ CV 3 %" for the subtitle.
std::string cv_line(const CommandRepeatability& c) {
  std::vector<std::string> parts;
  for (const FeatureSpread& f : c.spread) {
    if (f.feature != "pk1" && f.feature != "pk2" && f.feature != "pk4" &&
        f.feature != "delta_deg")
      continue;
    const std::string name = f.feature == "delta_deg" ? "δ" : f.feature;
    parts.push_back(f.cv ? fmt::format("{} CV {:.3g} %", name, 100 * *f.cv)
                         : fmt::format("{} CV –", name));
  }
  return fmt::format("{}", fmt::join(parts, ", "));
}

}  // namespace

void plot_repeats(const std::string& png_path, const RepeatCurves& curves,
                  const SeriesChannels& channels) {
  const CommandRepeatability& c = *curves.command;
  // Stacked over one time axis, the legend right of the first panel (the
  // others keep its room, so that all four have one width).
  Figure fig(png_path, 1400, 1700, 4, 1);
  fig.set_title(
      fmt::format("{} — {} repeats at P_d = ({:g}, {:g}), P_l = {:g} mm",
                  curves.session, curves.repeats.size(), c.theta_deg,
                  c.alpha_deg, c.distance_mm),
      fmt::format("thin: each push, thick: their mean, shaded: mean ± 1 sd\n{}",
                  cv_line(c)));
  const auto finger = std::find(channels.fingers.begin(),
                                channels.fingers.end(), curves.push_finger);
  const size_t pdc = static_cast<size_t>(finger - channels.fingers.begin());
  Panel haptic = repeats_panel(
      curves, pdc,
      fmt::format("(a) push finger {}: P_DC minus the push's baseline",
                  curves.push_finger),
      "ΔP_DC (counts)", true, false);
  fig.draw(0, haptic);
  const char* angles[3] = {"yaw", "pitch", "roll"};
  for (size_t a = 0; a < 3; ++a) {
    fig.draw(static_cast<int>(a + 1),
             repeats_panel(curves, channels.attitude + a,
                           fmt::format("({}) {} relative to the push's "
                                       "reference pose",
                                       static_cast<char>('b' + a), angles[a]),
                           fmt::format("{} (deg)", angles[a]), false, a == 2));
  }
  fig.finish();  // throws OutputError where the destructor would not
}

}  // namespace pushlab
