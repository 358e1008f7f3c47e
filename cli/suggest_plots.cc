// suggest.png of `pushlab suggest`: the surrogate's posterior mean and sd
// over (theta, alpha), the pushes done, the suggestions and the believed
// best with its interval.

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <utility>

#include "pushlab/report/plot.h"
#include "suggest.h"

namespace pushlab {
namespace {

const Color kPush{20, 20, 20};
const Color kHalo{255, 255, 255};
const Color kSuggestion{214, 39, 40};
const Color kBest{255, 165, 0};
const Color kOutline{0, 0, 0};
constexpr int kRasterPerStep = 6;
// A features surrogate of several GPs over more than this many distinct
// commands is drawn at half the raster: each GP's posterior sd costs
// (commands)^2 per raster point.
constexpr Eigen::Index kFineRasterCommands = 200;

// The plotted extent of one lattice axis: half a step beyond its ends (as
// reward-map's heat maps), one unit either side of a single value.
struct AxisExtent {
  double lo = 0, hi = 0, step = 0;
  int n = 2;
};

AxisExtent extent_of(const std::vector<double>& values,
                     int per_step = kRasterPerStep) {
  AxisExtent e;
  if (values.size() < 2) {
    e.lo = values.front() - 1;
    e.hi = values.front() + 1;
    e.step = 1;
    return e;
  }
  e.step = values[1] - values[0];
  e.lo = values.front() - e.step / 2;
  e.hi = values.back() + e.step / 2;
  e.n = static_cast<int>(values.size()) * per_step;
  return e;
}

Series marks(std::vector<double> x, std::vector<double> y, std::string label,
             Color color, const char* glyph, double scale) {
  Series s = line_series(std::move(x), std::move(y), std::move(label), color);
  s.marker_outline = kOutline;
  s.line = false;
  s.markers = true;
  s.marker = glyph;
  s.marker_scale = scale;
  return s;
}

// The surrogate's mean and sd over the raster at P_l = distance: one
// prediction for both panels.
std::array<Raster, 2> surfaces(const DirectionSearch& search,
                               const AxisExtent& t, const AxisExtent& a,
                               double distance) {
  const bool uses_distance = search.uses_distance;
  Raster r;
  r.nx = t.n;
  r.ny = a.n;
  r.x0 = t.lo;
  r.x1 = t.hi;
  r.y0 = a.lo;
  r.y1 = a.hi;
  Eigen::MatrixXd inputs(static_cast<Eigen::Index>(r.nx) * r.ny,
                         uses_distance ? 3 : 2);
  for (int iy = 0; iy < r.ny; ++iy) {
    for (int ix = 0; ix < r.nx; ++ix) {
      const Eigen::Vector3d c(t.lo + (ix + 0.5) * (t.hi - t.lo) / r.nx,
                              a.lo + (iy + 0.5) * (a.hi - a.lo) / r.ny,
                              distance);
      inputs.row(static_cast<Eigen::Index>(iy) * r.nx + ix) =
          search_input(c, uses_distance).transpose();
    }
  }
  const RewardSurface p = predict_reward(search, inputs);
  std::array<Raster, 2> out{r, r};
  for (int k = 0; k < 2; ++k) {
    Raster& o = out[static_cast<size_t>(k)];
    o.z.resize(static_cast<size_t>(inputs.rows()));
    for (Eigen::Index i = 0; i < inputs.rows(); ++i)
      o.z[static_cast<size_t>(i)] = k == 0 ? p.mean[i] : p.sd[i];
    const auto [lo, hi] = std::minmax_element(o.z.begin(), o.z.end());
    o.z_min = *lo;
    o.z_max = *hi > *lo ? *hi : *lo + 1e-12;
  }
  return out;
}

Panel panel_of(const DirectionSearch& search, const DirectionLattice& lattice,
               const SuggestContext& context, double distance, Raster raster,
               bool sd) {
  const AxisExtent t = extent_of(lattice.thetas), a = extent_of(lattice.alphas);
  const char* symbol = reward_names(context.reward).symbol;
  Panel p;
  p.title = sd ? fmt::format("posterior sd of {}", symbol)
               : fmt::format("posterior mean of {}", symbol);
  p.raster = std::move(raster);
  p.color_bar = ColorBar{
      fmt::format("{} of {} [reward units]", sd ? "sd" : "mean", symbol),
      p.raster->map, p.raster->z_min, p.raster->z_max};
  p.x_label = "θ [deg]";
  p.y_label = "α [deg]";
  p.x_range = std::make_pair(t.lo, t.hi);
  p.y_range = std::make_pair(a.lo, a.hi);
  p.x_tick = t.step;
  p.y_tick = a.step;
  p.grid = false;
  // One dot per direction pushed at this P_l, however often.
  Series pushes;
  const SearchObservations& obs = context.observations;
  std::set<std::pair<double, double>> pushed;
  long here = 0;
  for (Eigen::Index i = 0; i < obs.commands.rows(); ++i) {
    if (std::fabs(obs.commands(i, 2) - distance) > 1e-9) continue;
    ++here;
    pushed.insert({obs.commands(i, 0), obs.commands(i, 1)});
  }
  for (const auto& [theta, alpha] : pushed) {
    pushes.x.push_back(theta);
    pushes.y.push_back(alpha);
  }
  pushes.label =
      fmt::format("pushed ({} pushes in {} directions)", here, pushed.size());
  pushes.color = kPush;
  pushes.line = false;
  pushes.markers = true;
  pushes.dot_px = 3.5;
  pushes.marker_outline = kHalo;
  p.series.push_back(pushes);
  Series next = marks({}, {}, "next push (rank)", kSuggestion, "◆", 1.6);
  int rank = 0;
  for (const DirectionSuggestion& g : search.suggestions) {
    const Eigen::Vector3d c = lattice.command(g.cell);
    ++rank;
    const bool here = std::fabs(c[2] - distance) <= 1e-9;
    if (here) {
      next.x.push_back(c[0]);
      next.y.push_back(c[1]);
    }
    p.labels.push_back(
        {c[0] + t.step * 0.18, c[1] + a.step * 0.18,
         here ? std::to_string(rank) : fmt::format("{} (P_l {:g})", rank, c[2]),
         kHalo, 0.9, 0.0});
  }
  p.series.push_back(next);
  const Eigen::Vector3d b = lattice.command(search.best.cell);
  Series best = marks({b[0]}, {b[1]},
                      fmt::format("believed best ({:g}, {:g})", b[0], b[1]),
                      kBest, "✚", 2.0);
  p.series.push_back(best);
  if (search.best.interval) {
    const auto& ci = *search.best.interval;
    p.series.push_back(line_series({ci[0][0], ci[0][1]}, {b[1], b[1]},
                                   "95 % interval of the best", kBest, 2.0));
    p.series.push_back(
        line_series({b[0], b[0]}, {ci[1][0], ci[1][1]}, "", kBest, 2.0));
  }
  // One legend, under the mean: both panels mark the same things.
  p.legend = sd ? LegendPlace::kNone : LegendPlace::kBelow;
  return p;
}

// The subtitle's account of the surrogate: the reward GP's fit, or which
// features have GPs and how their reward is integrated.
std::string surrogate_text(const DirectionSearch& search,
                           const SearchSettings& s) {
  if (search.surrogate == SurrogateKind::kFeatures) {
    std::string names;
    for (const std::string& m : search.modelled) {
      names += names.empty() ? "" : ", ";
      names += m == "r_v" ? "R_V" : m;
    }
    return fmt::format(
        "GPs (Matérn 5/2) of {}; E[reward of one push] by Monte Carlo "
        "({} × {} draws)",
        names, s.latent_draws, s.noise_draws);
  }
  const GpHyperparameters& h = search.gps.front().hyperparameters();
  std::string lengths = fmt::format("ℓ_θ = {:.3g}°, ℓ_α = {:.3g}°",
                                    h.length_scales[0], h.length_scales[1]);
  if (search.uses_distance)
    lengths += fmt::format(", ℓ_P = {:.3g} mm", h.length_scales[2]);
  return fmt::format("GP (Matérn 5/2): {}, σ_f = {:.3g}, σ_n = {:.3g}", lengths,
                     h.signal_sd, h.noise_sd);
}

}  // namespace

void plot_suggest(const std::string& png_path, const DirectionSearch& search,
                  const DirectionLattice& lattice,
                  const SuggestContext& context) {
  const Eigen::Vector3d b = lattice.command(search.best.cell);
  const std::string model = surrogate_text(search, context.search);
  Figure fig(png_path, 1500, 760, 1, 2);
  fig.set_title(
      fmt::format("{} — next push for {} at P_l = {:g} mm ({} of {} pushes "
                  "used)",
                  context.session, reward_names(context.reward).title, b[2],
                  context.used, context.pushes),
      fmt::format(
          "{}\n{}; believed best ({:g}, {:g}) = {:.3g} ± {:.2g}{}",
          context.settings_text, model, b[0], b[1], search.best.mean,
          search.best.sd,
          search.best.probability
              ? fmt::format(", P(best) = {:.2f}", *search.best.probability)
              : ""));
  const bool coarse =
      search.gps.size() > 1 &&
      search.gps.front().data().inputs.rows() > kFineRasterCommands;
  const int per_step = coarse ? kRasterPerStep / 2 : kRasterPerStep;
  const AxisExtent t = extent_of(lattice.thetas, per_step),
                   a = extent_of(lattice.alphas, per_step);
  std::array<Raster, 2> rasters = surfaces(search, t, a, b[2]);
  fig.draw(0, panel_of(search, lattice, context, b[2], std::move(rasters[0]),
                       false));
  fig.draw(
      1, panel_of(search, lattice, context, b[2], std::move(rasters[1]), true));
  fig.finish();
}

}  // namespace pushlab
