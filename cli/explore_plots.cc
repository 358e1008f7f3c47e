// The figures of `pushlab explore`: the pushes each strategy needed to find
// the best direction, and the regret and the found fraction against pushes.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "explore.h"
#include "pushlab/report/plot.h"
#include "pushlab/stats/resampling.h"

namespace pushlab {
namespace {

std::string found_text(const FoundSummary& f) {
  auto number = [](const std::optional<double>& v) {
    return v ? fmt::format("{:g}", *v) : std::string("-");
  };
  return fmt::format("median {} [{}, {}], {}/{} found", number(f.median),
                     number(f.ci_low), number(f.ci_high), f.found, f.runs);
}

std::string subtitle(const ExploreContext& c) {
  const ExploreSettings& s = c.settings;
  const Eigen::Vector3d best = s.lattice.command(c.truth.best);
  const Eigen::Vector3d haptic = s.lattice.command(c.truth.haptic_best);
  return fmt::format(
      "{}; suggest: {}\ntrue best ({:g}, {:g}), P_l {:g} mm (R_H alone: "
      "({:g}, {:g})); {} cells, {} runs × {} pushes, noise ×{:g}; found: "
      "within one cell, to the end",
      c.settings_text,
      s.search.surrogate == SurrogateKind::kFeatures
          ? "GPs of the features, E[reward of a push]"
          : "a GP of the reward",
      best[0], best[1], best[2], haptic[0], haptic[1], s.lattice.size(), s.runs,
      c.budget, s.noise);
}

}  // namespace

void plot_pushes_to_find(const std::string& png_path,
                         const std::vector<StrategyResult>& results,
                         const ExploreContext& context) {
  Panel p;
  p.title = "pushes until the believed best direction is found";
  p.x_label = "strategy (numbered as in the legend)";
  p.y_label = "pushes to find the best direction";
  const double not_found = context.budget + 4;
  p.x_range = std::make_pair(0.4, results.size() + 0.6);
  p.y_range = std::make_pair(0.0, not_found + 3);
  p.x_tick = 1;
  for (size_t i = 0; i < results.size(); ++i) {
    const StrategyResult& r = results[i];
    const Color color = palette_color(static_cast<int>(i));
    const double x = static_cast<double>(i + 1);
    Series runs = dot_series({}, {}, "", with_alpha(color, 0.55), 3);
    Series missed = dot_series({}, {}, "", color, 0);
    for (size_t run = 0; run < r.campaigns.size(); ++run) {
      // Spread the runs over the column, the same offsets every time.
      const double dx =
          0.3 * (static_cast<double>((run * 37) % 101) / 100.0 - 0.5);
      const auto& f = r.campaigns[run].found_at;
      (f ? runs : missed).x.push_back(x + dx);
      (f ? runs : missed).y.push_back(f ? *f : not_found);
    }
    p.series.push_back(runs);
    if (!missed.x.empty()) {
      missed.markers = true;
      missed.dot_px = 0;
      missed.marker = "×";
      missed.marker_scale = 0.8;
      p.series.push_back(missed);
    }
    const FoundSummary& f = r.found;
    if (f.median) {
      p.series.push_back(
          line_series({x - 0.25, x + 0.25}, {*f.median, *f.median},
                      fmt::format("{} {}: {}", i + 1,
                                  strategy_title(r.strategy), found_text(f)),
                      color, 4));
    } else {
      p.series.push_back(
          line_series({}, {},
                      fmt::format("{} {}: {}", i + 1,
                                  strategy_title(r.strategy), found_text(f)),
                      color, 4));
    }
    if (f.ci_low) {
      p.series.push_back(line_series(
          {x, x}, {*f.ci_low, f.ci_high.value_or(not_found)}, "", color, 2));
    }
  }
  p.lines.push_back(
      RefLine{static_cast<double>(context.settings.lattice.size()), false,
              Color{0, 0, 0, 0.6}, 2, "every cell of the grid once"});
  p.lines.push_back(RefLine{not_found, false, Color{120, 120, 120, 0.6}, 3,
                            "× not found within the budget"});
  p.legend = LegendPlace::kBelow;
  Figure fig(png_path, 1300, 950);
  fig.set_title(fmt::format("{} — pushes to find the best push direction "
                            "(median, 95 % interval, every run)",
                            context.simulator),
                subtitle(context));
  fig.draw(0, p);
  fig.finish();
}

void plot_regret(const std::string& png_path,
                 const std::vector<StrategyResult>& results,
                 const ExploreContext& context) {
  Panel regret, found;
  regret.title = "regret of the believed best: median, 2.5-97.5 % band";
  regret.y_label = "R_total(best) − R_total(believed) [1]";
  regret.show_x_labels = false;
  found.title = "runs whose believed best is found (within one cell, stays)";
  found.x_label = "pushes done";
  found.y_label = "fraction of runs";
  found.y_range = std::make_pair(0.0, 1.02);
  for (size_t i = 0; i < results.size(); ++i) {
    const StrategyResult& r = results[i];
    const Color color = palette_color(static_cast<int>(i));
    const size_t budget = r.campaigns.front().regret.size();
    std::vector<double> x, median, lo, hi, fraction;
    for (size_t n = 0; n < budget; ++n) {
      std::vector<double> values;
      long within = 0;
      for (const Campaign& c : r.campaigns) {
        values.push_back(c.regret[n]);
        within += c.found_at && *c.found_at <= static_cast<int>(n + 1);
      }
      x.push_back(static_cast<double>(n + 1));
      median.push_back(percentile(values, 0.5));
      lo.push_back(percentile(values, 0.025));
      hi.push_back(percentile(values, 0.975));
      fraction.push_back(static_cast<double>(within) /
                         static_cast<double>(r.campaigns.size()));
    }
    Polygon band;
    band.x = x;
    band.y = hi;
    for (size_t k = x.size(); k-- > 0;) {
      band.x.push_back(x[k]);
      band.y.push_back(lo[k]);
    }
    band.fill = with_alpha(color, 0.18);
    regret.polygons.push_back(band);
    regret.series.push_back(
        line_series(x, median, strategy_title(r.strategy), color, 2));
    found.series.push_back(
        line_series(x, fraction, strategy_title(r.strategy), color, 2));
  }
  regret.legend = LegendPlace::kTopRight;
  found.legend = LegendPlace::kNone;  // the colours of the panel above
  const double budget = context.budget;
  regret.x_range = found.x_range = std::make_pair(0.0, budget + 1);
  Figure fig(png_path, 1200, 1000, 2, 1);
  fig.set_title(fmt::format("{} — regret and found fraction over pushes",
                            context.simulator),
                subtitle(context));
  fig.draw(0, regret);
  fig.draw(1, found);
  fig.finish();
}

}  // namespace pushlab
