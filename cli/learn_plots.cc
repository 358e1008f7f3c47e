// The figures of `pushlab learn`: learning curves with a band over runs
// (Figs. 5.13, 5.16, 5.18, 5.21), baseline and parameter traces (Figs. 5.14,
// 5.19), learned paths in 3-D (Figs. 5.15, 5.17, 5.20, 5.22) and the
// learning speed of every combination (Fig. 5.23).

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "learn.h"
#include "pushlab/report/plot.h"

namespace pushlab {
namespace {

const Color kRun{150, 150, 150, 0.7};

std::string cell_name(const LearnCell& c) {
  return fmt::format("{} with {} rewards",
                     c.algo == "enac" ? "eNAC" : "REINFORCE", c.rewards);
}

Color cell_color(const LearnCell& c) {
  const int base = c.algo == "enac" ? 2 : 0;
  return palette_color(base + (c.rewards == "visual-haptic" ? 1 : 0));
}

struct Band {
  std::vector<double> x, mean, lo, hi;
};

// Mean over runs of each run's smoothed curve, with +-1 sd over runs or
// (of_mean) the mean's 95 % interval, +-1.96 sd / sqrt(runs).
Band band(const LearnCell& c, bool visual, bool of_mean = false) {
  Band b;
  if (c.runs.empty()) return b;
  const size_t n = c.runs[0].reward.size();
  const int w = smoothing_window(n, PlateauSettings{});
  std::vector<std::vector<double>> smooth;
  for (const LearningRun& r : c.runs)
    smooth.push_back(centred_moving_average(visual ? r.visual : r.reward, w));
  for (size_t j = 0; j < n; ++j) {
    double m = 0, ss = 0;
    for (const auto& s : smooth) m += s[j];
    m /= static_cast<double>(smooth.size());
    for (const auto& s : smooth) ss += (s[j] - m) * (s[j] - m);
    double sd = smooth.size() > 1
                    ? std::sqrt(ss / static_cast<double>(smooth.size() - 1))
                    : 0.0;
    if (of_mean) sd *= 1.96 / std::sqrt(static_cast<double>(smooth.size()));
    b.x.push_back(static_cast<double>(j + 1));
    b.mean.push_back(m);
    b.lo.push_back(m - sd);
    b.hi.push_back(m + sd);
  }
  return b;
}

Polygon band_polygon(const Band& b, Color c) {
  Polygon p;
  p.x = b.x;
  p.y = b.hi;
  for (size_t i = b.x.size(); i-- > 0;) {
    p.x.push_back(b.x[i]);
    p.y.push_back(b.lo[i]);
  }
  p.fill = with_alpha(c, 0.25);
  return p;
}

Panel curve_panel(const LearnCell& c, bool visual) {
  const Band b = band(c, visual);
  const auto& plateaus = visual ? c.visual_plateau : c.reward_plateau;
  const EpisodesSummary s = summarize_episodes(plateaus);
  double plateau = 0, threshold = 0;
  for (const PlateauResult& p : plateaus)
    plateau += p.plateau, threshold += p.threshold;
  plateau /= static_cast<double>(plateaus.size());
  threshold /= static_cast<double>(plateaus.size());
  const int w = smoothing_window(b.x.size(), PlateauSettings{});
  Panel p;
  p.title = visual ? "visual part of the episode reward (k = [1, 0])"
                   : "episode reward (Eq. 5.36)";
  p.x_label = "episode";
  p.y_label = visual ? "visual episode reward [rad]" : "episode reward [1]";
  const Color col = cell_color(c);
  p.series.push_back(line_series(b.x,
                                 visual ? c.runs[0].visual : c.runs[0].reward,
                                 "run 0, each episode", kRun, 0.6));
  p.polygons.push_back(band_polygon(b, col));
  p.series.push_back(line_series(
      b.x, b.mean,
      fmt::format("mean of {} runs ({}-episode moving average), band ±1 sd",
                  c.runs.size(), w),
      col, 2.2));
  p.lines.push_back({plateau,
                     false,
                     {0, 0, 0, 0.7},
                     2,
                     fmt::format("mean plateau {:.3g}", plateau)});
  p.lines.push_back({threshold,
                     false,
                     {0, 0, 0, 0.4},
                     3,
                     fmt::format("95 % of the rise {:.3g}", threshold)});
  if (s.n > 0) {
    p.lines.push_back(
        {s.mean,
         true,
         {214, 39, 40, 0.8},
         2,
         s.has_interval
             ? fmt::format("episodes to plateau {:.0f} [{:.0f}, {:.0f}]",
                           s.mean, s.ci_low, s.ci_high)
             : fmt::format("episodes to plateau {:.0f}", s.mean)});
  }
  p.legend = LegendPlace::kBelow;
  return p;
}

}  // namespace

void plot_learning_curves(const std::string& png_path, const LearnCell& c,
                          const std::string& context) {
  const bool both = c.rewards != "visual";
  Figure fig(png_path, 1400, both ? 1200 : 750, both ? 2 : 1, 1);
  fig.set_title("Learning curve: " + cell_name(c), context);
  fig.draw(0, curve_panel(c, false));
  if (both) fig.draw(1, curve_panel(c, true));
  fig.finish();  // throws OutputError where the destructor would not
}

void plot_traces(const std::string& png_path, const LearnCell& c,
                 const std::string& context) {
  Figure fig(png_path, 1400, 1100, 2, 1);
  fig.set_title("Baseline and policy parameters: " + cell_name(c), context);
  const size_t n = c.runs[0].reward.size();
  std::vector<double> x(n);
  for (size_t j = 0; j < n; ++j) x[j] = static_cast<double>(j + 1);
  for (int panel = 0; panel < 2; ++panel) {
    std::vector<double> mean(n, 0.0);
    std::vector<long> count(n, 0);
    for (const LearningRun& r : c.runs) {
      const auto& v = panel == 0 ? r.baseline : r.max_param;
      for (size_t j = 0; j < n; ++j)
        if (std::isfinite(v[j])) mean[j] += v[j], ++count[j];
    }
    for (size_t j = 0; j < n; ++j)
      mean[j] = count[j] ? mean[j] / static_cast<double>(count[j])
                         : std::numeric_limits<double>::quiet_NaN();
    Panel p;
    p.x_label = "episode";
    if (panel == 0) {
      p.title = c.algo == "enac"
                    ? "baseline: the regression's J of each 50-roll-out batch"
                    : "baseline b (running mean, Eq. 5.17)";
      p.y_label = "baseline [1]";
    } else {
      p.title = "largest policy parameter |θ_i|";
      p.y_label = "max |θ_i| [1]";
    }
    p.series.push_back(
        line_series(x, panel == 0 ? c.runs[0].baseline : c.runs[0].max_param,
                    "run 0", kRun, 1.0));
    p.series.push_back(
        line_series(x, mean, fmt::format("mean over {} runs", c.runs.size()),
                    cell_color(c), 2.0));
    p.legend = LegendPlace::kBottomRight;
    fig.draw(panel, p);
  }
  fig.finish();  // throws OutputError where the destructor would not
}

void plot_paths(const std::string& png_path, const LearnCell& c,
                const std::string& context) {
  Panel3D p;
  p.title = fmt::format("{} learned paths (mean actions from x_0 = 0)",
                        c.runs.size());
  p.x_label = "x1 [mm]";
  p.y_label = "x2 [mm]";
  p.z_label = "x3 [mm]";
  double reach = 1, x_lo = 0, x_hi = 1;
  for (size_t r = 0; r < c.runs.size(); ++r) {
    const auto& path = c.runs[r].path;
    for (size_t k = 1; k < path.size(); ++k) {
      Arrow3 a;
      a.from = {path[k - 1][0], path[k - 1][1], path[k - 1][2]};
      a.to = {path[k][0], path[k][1], path[k][2]};
      a.color = palette_color(static_cast<int>(r % 10));
      a.head = k + 1 == path.size() ? 0.5 : 0;
      a.width = 1.5;
      p.arrows.push_back(a);
      reach = std::max({reach, std::fabs(path[k][1]), std::fabs(path[k][2])});
      x_lo = std::min(x_lo, path[k][0]);
      x_hi = std::max(x_hi, path[k][0]);
    }
  }
  reach *= 1.1;
  p.range = {{{x_lo, x_hi * 1.05}, {-reach, reach}, {-reach, reach}}};
  p.legend = LegendPlace::kNone;
  Figure fig(png_path, 1200, 1000);
  fig.set_title("Learned push paths: " + cell_name(c), context);
  fig.draw3d(0, p);
  fig.finish();  // throws OutputError where the destructor would not
}

void plot_learning_speed(const std::string& png_path,
                         const std::vector<LearnCell>& cells,
                         const std::string& context) {
  Panel p;
  p.title =
      "visual part of the episode reward: mean over runs (moving average), "
      "its 95 % band; dashed: mean episodes to plateau";
  p.x_label = "episode";
  p.y_label = "visual episode reward [rad]";
  for (const LearnCell& c : cells) {
    const Band b = band(c, true, true);
    const EpisodesSummary s = summarize_episodes(c.visual_plateau);
    p.polygons.push_back(band_polygon(b, cell_color(c)));
    p.series.push_back(line_series(
        b.x, b.mean,
        s.n ? fmt::format(
                  "{}: {:.0f} episodes to plateau{}", cell_name(c), s.mean,
                  s.has_interval
                      ? fmt::format(" [{:.0f}, {:.0f}]", s.ci_low, s.ci_high)
                      : "")
            : cell_name(c),
        cell_color(c), 2.2));
    if (s.n)
      p.lines.push_back({s.mean, true, with_alpha(cell_color(c), 0.8), 2, ""});
  }
  p.legend = LegendPlace::kBottomRight;
  Figure fig(png_path, 1400, 800);
  fig.set_title("Learning speed (Fig. 5.23)", context);
  fig.draw(0, p);
  fig.finish();  // throws OutputError where the destructor would not
}

}  // namespace pushlab
