// The figures of `pushlab reward-map`: heat maps over (theta, alpha), the
// rotation axes in 3-D, the covariance diagram and the pK' sensitivity.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "pushlab/report/plot.h"
#include "pushlab/report/scatter_matrix.h"
#include "pushlab/report/surface.h"
#include "reward_map.h"

namespace pushlab {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
// Marks that stay visible on every colour of viridis and on white.
const Color kBest{214, 39, 40};
const Color kMaximum{230, 60, 230};
const Color kOutline{0, 0, 0};
const Color kHalo{255, 255, 255};
const Color kCell{20, 20, 20};
const Color kMissing{150, 150, 150};

std::string reward_units(RewardKind kind, const RewardSettings& settings) {
  switch (kind) {
    case RewardKind::kHaptic:
      return "R_H [1] (− standardised distance to pK')";
    case RewardKind::kVisual:
      return "R_V [rad] (V_r · V_r')";
    default:
      return fmt::format("R_total = {:g} R_H + {:g} R_V [1]", settings.w_h,
                         settings.w_v);
  }
}

// The smallest spacing of sorted distinct values (the grid step), or
// `fallback` for a single value.
double step_of(const std::vector<double>& values, double fallback) {
  double step = std::numeric_limits<double>::infinity();
  for (size_t i = 1; i < values.size(); ++i)
    step = std::min(step, values[i] - values[i - 1]);
  return std::isfinite(step) ? step : fallback;
}

// Markers only (no line), with an outline that shows on any colour.
Series marks(std::vector<double> x, std::vector<double> y, std::string label,
             Color color, std::optional<Color> outline, const char* glyph,
             double scale) {
  Series s = line_series(std::move(x), std::move(y), std::move(label), color);
  s.marker_outline = outline;
  s.line = false;
  s.markers = true;
  s.marker = glyph;
  s.marker_scale = scale;
  return s;
}

std::string cell_text(double theta, double alpha) {
  return fmt::format("({:g}, {:g})", theta, alpha);
}

// One heat-map panel of `values` (cell means on map's lattice): the smooth
// surface, every cell, the local maxima, the best cell and the sub-grid
// optimum. `compact` drops the per-item legend (small multiples).
Panel heatmap_panel(const RewardMap& map, RewardKind kind,
                    const RewardOptimum& optimum, bool compact,
                    std::string* method = nullptr) {
  const double ht = step_of(map.thetas, step_of(map.alphas, 1.0));
  const double ha = step_of(map.alphas, ht);
  const double t0 = map.thetas.front() - ht / 2,
               t1 = map.thetas.back() + ht / 2;
  const double a0 = map.alphas.front() - ha / 2,
               a1 = map.alphas.back() + ha / 2;

  std::vector<double> xs, ys, vs;
  Series cells, missing;
  for (const RewardCell& c : map.cells) {
    const auto& s = c.reward[index_of(kind)];
    if (s.mean) {
      xs.push_back(c.theta_deg);
      ys.push_back(c.alpha_deg);
      vs.push_back(*s.mean);
      cells.x.push_back(c.theta_deg);
      cells.y.push_back(c.alpha_deg);
    } else {
      missing.x.push_back(c.theta_deg);
      missing.y.push_back(c.alpha_deg);
    }
  }
  // About 16 lattice points per grid step (~5 px), within a sensible size.
  SurfaceLattice lattice;
  lattice.nx = std::clamp(static_cast<int>((t1 - t0) / ht * 16) + 1, 40, 320);
  lattice.ny = std::clamp(static_cast<int>((a1 - a0) / ha * 16) + 1, 40, 320);
  lattice.x0 = t0;
  lattice.x1 = t1;
  lattice.y0 = a0;
  lattice.y1 = a1;
  const Surface surface = interpolate_surface(xs, ys, vs, lattice, ht, ha);
  if (method) *method = surface.method;

  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : surface.z) {
    if (!std::isnan(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  for (double v : vs) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!(hi > lo)) lo -= 0.5, hi += 0.5;

  Panel p;
  p.x_label = "θ [deg]";
  p.y_label = "α [deg]";
  p.x_range = std::make_pair(t0, t1);
  p.y_range = std::make_pair(a0, a1);
  p.x_tick = ht;
  p.y_tick = ha;
  p.grid = false;
  Raster r;
  r.nx = lattice.nx;
  r.ny = lattice.ny;
  // Lattice points are the centres of the raster's cells.
  const double dx = (t1 - t0) / std::max(1, lattice.nx - 1),
               dy = (a1 - a0) / std::max(1, lattice.ny - 1);
  r.x0 = t0 - dx / 2;
  r.x1 = t1 + dx / 2;
  r.y0 = a0 - dy / 2;
  r.y1 = a1 + dy / 2;
  r.z = surface.z;
  r.z_min = lo;
  r.z_max = hi;
  p.raster = r;
  p.color_bar = ColorBar{reward_units(kind, map.settings), r.map, lo, hi};

  cells.label = compact ? "" : "grid cell (mean over its pushes)";
  cells.color = kCell;
  cells.line = false;
  cells.markers = true;
  cells.dot_px = compact ? 2.5 : 3.5;
  cells.marker_outline = kHalo;
  p.series.push_back(cells);
  const double big = compact ? 0.75 : 1.0;
  if (!missing.x.empty()) {
    p.series.push_back(marks(missing.x, missing.y,
                             compact ? "" : "cell without this reward",
                             kMissing, std::nullopt, "○", 1.2));
  }
  std::vector<double> mx, my;
  for (const GridPoint& m : optimum.local_maxima) {
    mx.push_back(m.x);
    my.push_back(m.y);
  }
  p.series.push_back(marks(mx, my,
                           compact ? "" : "local maximum (8-neighbourhood)",
                           kMaximum, kOutline, "▲", 1.6 * big));
  if (optimum.grid) {
    const GridPoint& b = *optimum.grid;
    const SubgridOptimum& sub = optimum.subgrid;
    p.series.push_back(marks({b.x}, {b.y},
                             compact
                                 ? ""
                                 : fmt::format("best cell {} = {:.3g}",
                                               cell_text(b.x, b.y), b.value),
                             kBest, kOutline, "★", 2.4 * big));
    p.series.push_back(marks(
        {sub.x}, {sub.y},
        compact ? ""
                : fmt::format("sub-grid optimum ({:.1f}, {:.1f}) = {:.3g}",
                              sub.x, sub.y, sub.value),
        kOutline, kHalo, "✚", 1.3 * big));
  }
  // The value of each local maximum beside it.
  for (const GridPoint& m : optimum.local_maxima) {
    p.labels.push_back({m.x + 0.12 * ht, m.y + 0.22 * ha,
                        fmt::format("{:.3g}", m.value), kOutline,
                        compact ? 0.7 : 0.85, 0.0});
  }
  p.legend = compact ? LegendPlace::kNone : LegendPlace::kBelow;
  return p;
}

std::string counts_text(const RewardMap& map, RewardKind kind) {
  const long out = map.left_out(kind);
  return fmt::format(
      "{} pushes in {} cells, {} left out{}", map.pushes.size(),
      map.cells.size(), out,
      out > 0 ? fmt::format(" ({})", left_out_reason(kind)) : "");
}

}  // namespace

void plot_reward_heatmap(const std::string& png_path, const RewardMap& map,
                         RewardKind kind, const MapContext& context) {
  std::string method;
  const Panel panel =
      heatmap_panel(map, kind, map.optimum[index_of(kind)], false, &method);
  Figure fig(png_path, 1150, 900);
  fig.set_title(
      fmt::format("{} — {} over push directions, P_l = {:g} mm",
                  context.session, reward_names(kind).title, map.distance_mm),
      fmt::format("{}\n{}; surface: {} interpolation of the cell "
                  "means",
                  context.settings, counts_text(map, kind), method));
  fig.draw(0, panel);
  fig.finish();  // here, so that a failed write is an error
}

void plot_rotation_axes(const std::string& png_path, const RewardMap& map,
                        const MapContext& context) {
  const RewardSettings& s = map.settings;
  double largest = 0, lo = std::numeric_limits<double>::infinity(), hi = -lo;
  long drawn = 0;
  for (size_t i = 0; i < map.pushes.size(); ++i) {
    if (!map.pushes[i].vr) continue;
    const auto& v = *map.pushes[i].vr;
    largest =
        std::max(largest, std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]));
    if (const auto& t = map.rewards[i].r_total)
      lo = std::min(lo, *t), hi = std::max(hi, *t);
  }
  if (!(largest > 0)) largest = 1 / 57.3;
  if (!std::isfinite(lo)) lo = 0, hi = 1;
  if (!(hi > lo)) lo -= 0.5, hi += 0.5;

  // In degrees (axis x angle): readable ticks, and the thesis reports
  // rotations in degrees.
  constexpr double kDeg = 180.0 / M_PI;
  largest *= kDeg;
  Panel3D p;
  p.x_label = "V_x [deg]";
  p.y_label = "V_y [deg]";
  p.z_label = "V_z [deg]";
  // Look across the expected axis: a -Y (pitch) cone from the side, a
  // plane of axes about Z (yaw) nearly face on.
  p.azimuth_deg = std::fabs(s.axis[1]) > 0.5 ? 62 : 28;
  p.altitude_deg = 22;
  const double l = largest * 1.1;
  p.range = {{{-l, l}, {-l, l}, {-l, l}}};
  p.color_bar =
      ColorBar{reward_units(RewardKind::kCombined, s), viridis(), lo, hi};
  p.legend = LegendPlace::kTopLeft;
  const ColorMap map_colors = viridis();
  // Thin lines through the origin along each axis: depth cues for the
  // arrows.
  for (int k = 0; k < 3; ++k) {
    Arrow3 axis;
    axis.from[k] = -l;
    axis.to[k] = l;
    axis.color = Color{170, 170, 170};
    axis.width = 0.8;
    axis.head = 0;
    axis.layer = -1;
    p.arrows.push_back(axis);
  }
  for (size_t i = 0; i < map.pushes.size(); ++i) {
    if (!map.pushes[i].vr) continue;
    ++drawn;
    Arrow3 a;
    const auto& v = *map.pushes[i].vr;
    a.to = {v[0] * kDeg, v[1] * kDeg, v[2] * kDeg};
    a.width = 1.5;
    a.head = 0.12;
    if (const auto& t = map.rewards[i].r_total) {
      a.color = map_colors.at((*t - lo) / (hi - lo));
      a.label = "a push's V_r (colour: its R_total)";
    } else {
      a.color = kMissing;
      a.label = "no R_total (haptic features missing)";
    }
    p.arrows.push_back(a);
  }
  Arrow3 expected;
  expected.to = {s.axis[0] * largest, s.axis[1] * largest, s.axis[2] * largest};
  expected.color = kBest;
  expected.width = 3.5;
  expected.line_style = 2;
  expected.head = 0.12;
  expected.layer = 1;
  expected.label =
      fmt::format("expected axis V_r' = [{:g}, {:g}, {:g}] (× max |V_r|)",
                  s.axis[0], s.axis[1], s.axis[2]);
  p.arrows.push_back(expected);

  Figure fig(png_path, 1100, 950);
  fig.set_title(
      fmt::format("{} — rotation axes V_r of the pushes, P_l = {:g} mm",
                  context.session, map.distance_mm),
      fmt::format("{} arrows from the origin (of {} pushes; {} without V_r), "
                  "coloured by R_total\n{}",
                  drawn, map.pushes.size(), map.pushes.size() - drawn,
                  context.settings));
  fig.draw3d(0, p);
  fig.finish();
}

void plot_covariance_diagram(const std::string& png_path,
                             const DiagramColumns& columns,
                             const MapContext& context, size_t pushes) {
  ScatterMatrix m;
  m.title = fmt::format(
      "{} — covariance diagram of push parameters and "
      "haptic and visual features",
      context.session);
  std::string constant;
  for (const auto& c : columns.constant)
    constant += (constant.empty() ? "" : ", ") + c;
  m.subtitle = fmt::format(
      "{} pushes; Pearson r over each pair's complete rows; |r| ≥ 0.8 "
      "framed red with its least-squares line{}",
      pushes, constant.empty() ? "" : "; constant, left out: " + constant);
  m.labels = columns.labels;
  m.columns = columns.values;
  for (size_t k = 0; k < m.columns.size(); ++k) {
    for (double& v : m.columns[k]) v *= columns.figure_scale[k];
  }
  m.size_px = std::clamp(static_cast<int>(columns.values.size()) * 160 + 200,
                         800, 2000);
  if (m.columns.empty()) {
    // Nothing varies: a figure that says so rather than none.
    Figure fig(png_path, 900, 400);
    fig.set_title(m.title, "no column varies over these pushes: " + constant);
    fig.finish();
    return;
  }
  plot_scatter_matrix(png_path, m);
}

void plot_sensitivity_overview(const std::string& png_path,
                               const std::vector<SensitivityResult>& results,
                               const MapContext& context) {
  const int n = static_cast<int>(results.size());
  const int cols = n <= 4 ? n : (n <= 6 ? 3 : 4);
  const int rows = (n + cols - 1) / cols;
  Figure fig(png_path, 640 * cols, 500 * rows + 100, rows, cols);
  fig.set_text_scale(0.75);
  long moved = 0, far = 0;
  for (const auto& r : results) {
    moved += r.combined_moved;
    far += r.combined_shift > 1;
  }
  fig.set_title(
      fmt::format("{} — {} for a family of pK' (P_l = {:g} mm)",
                  context.session, reward_names(RewardKind::kHaptic).title,
                  results.front().map.distance_mm),
      fmt::format(
          "best combined cell moved in {} of {} members ({} by more "
          "than one cell); ★ best R_H cell, ▲ R_H local maxima, titles: best "
          "R_total cell\n{}",
          moved, n - 1, far, context.settings));
  for (int i = 0; i < n; ++i) {
    const SensitivityResult& r = results[i];
    Panel p = heatmap_panel(r.map, RewardKind::kHaptic,
                            r.map.optimum[index_of(RewardKind::kHaptic)], true);
    const auto& cb = r.map.optimum[index_of(RewardKind::kCombined)].grid;
    p.title = fmt::format("{} → best {}{}", r.member.description,
                          cb ? cell_text(cb->x, cb->y) : "—",
                          r.combined_moved ? " moved" : "");
    p.color_bar->label = "R_H [1]";
    fig.draw(i, p);
  }
  fig.finish();
}

}  // namespace pushlab
