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
const Color kBorderMaximum{255, 165, 0};
// A sensitivity panel whose own values span less than this fraction of the
// shared colour scale shows next to nothing on it: a note in it says so.
constexpr double kFlatOnSharedScale = 0.2;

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

// The smallest and largest finite value (inf, -inf for none).
std::pair<double, double> finite_range(const std::vector<double>& values) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  return {lo, hi};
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

// The (theta, alpha) extent of a map: grid steps and the lattice's ends,
// half a step beyond the outer cells.
struct MapExtent {
  double ht = 1, ha = 1, t0 = 0, t1 = 1, a0 = 0, a1 = 1;
};

MapExtent extent_of(const RewardMap& map) {
  MapExtent e;
  e.ht = step_of(map.thetas, step_of(map.alphas, 1.0));
  e.ha = step_of(map.alphas, e.ht);
  e.t0 = map.thetas.front() - e.ht / 2;
  e.t1 = map.thetas.back() + e.ht / 2;
  e.a0 = map.alphas.front() - e.ha / 2;
  e.a1 = map.alphas.back() + e.ha / 2;
  return e;
}

// The lattice positions without a value of `kind`: hatched boxes (legend:
// why), which the surface is blanked over. `compact`: no legend labels.
std::vector<Polygon> missing_cells(const RewardMap& map, RewardKind kind,
                                   const MapExtent& e, bool compact,
                                   std::vector<CellBox>& boxes) {
  const std::vector<double> te = cell_edges(map.thetas, e.ht),
                            ae = cell_edges(map.alphas, e.ha);
  const GridValues values = map.values(kind), grid = map.commanded();
  std::vector<Polygon> out;
  for (size_t i = 0; i < map.thetas.size(); ++i) {
    for (size_t j = 0; j < map.alphas.size(); ++j) {
      if (values.has(i, j)) continue;
      const CellBox b{te[i], te[i + 1], ae[j], ae[j + 1]};
      boxes.push_back(b);
      Polygon p;
      p.x = {b.x0, b.x1, b.x1, b.x0};
      p.y = {b.y0, b.y0, b.y1, b.y1};
      p.edge = kMissing;
      if (grid.has(i, j)) {
        p.fill = Color{225, 225, 225};
        p.hatch = 3;
        p.label =
            fmt::format("no {} (needs {}): not interpolated",
                        reward_names(kind).symbol, reward_names(kind).needs);
      } else {
        p.fill = Color{255, 255, 255};
        p.hatch = 4;
        p.hatch_color = Color{170, 170, 170};
        p.label = "no push commanded here";
      }
      if (compact) p.label.clear();
      out.push_back(std::move(p));
    }
  }
  return out;
}

// The raster of the cell means: a smooth surface through the cells that
// have a value, blank over those that have none.
Raster surface_raster(const RewardMap& map, RewardKind kind, const MapExtent& e,
                      const std::vector<CellBox>& blank, std::string* method) {
  std::vector<double> xs, ys, vs;
  for (const RewardCell& c : map.cells) {
    if (const auto& mean = c.reward[index_of(kind)].mean) {
      xs.push_back(c.theta_deg);
      ys.push_back(c.alpha_deg);
      vs.push_back(*mean);
    }
  }
  // About 16 lattice points per grid step (~5 px), within a sensible size.
  SurfaceLattice lattice;
  lattice.nx =
      std::clamp(static_cast<int>((e.t1 - e.t0) / e.ht * 16) + 1, 40, 320);
  lattice.ny =
      std::clamp(static_cast<int>((e.a1 - e.a0) / e.ha * 16) + 1, 40, 320);
  lattice.x0 = e.t0;
  lattice.x1 = e.t1;
  lattice.y0 = e.a0;
  lattice.y1 = e.a1;
  Surface surface = interpolate_surface(xs, ys, vs, lattice, e.ht, e.ha);
  blank_boxes(surface, lattice, blank);
  if (method) *method = surface.method;

  auto [lo, hi] = finite_range(surface.z);
  for (double v : vs) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!(hi > lo)) lo -= 0.5, hi += 0.5;
  Raster r;
  r.nx = lattice.nx;
  r.ny = lattice.ny;
  // Lattice points are the centres of the raster's cells.
  const double dx = (e.t1 - e.t0) / std::max(1, lattice.nx - 1),
               dy = (e.a1 - e.a0) / std::max(1, lattice.ny - 1);
  r.x0 = e.t0 - dx / 2;
  r.x1 = e.t1 + dx / 2;
  r.y0 = e.a0 - dy / 2;
  r.y1 = e.a1 + dy / 2;
  r.z = std::move(surface.z);
  r.z_min = lo;
  r.z_max = hi;
  return r;
}

std::string angle_pair(double theta, double alpha, int decimals) {
  return fmt::format("({:.{}f}°, {:.{}f}°)", theta, decimals, alpha, decimals);
}

// The local maxima, inside the grid and on its border (where a maximum may
// be one only because the grid ends), each with its value beside it.
void add_maxima(Panel& p, const RewardOptimum& optimum, const MapExtent& e,
                bool compact) {
  const double big = compact ? 0.75 : 1.0;
  std::vector<double> mx, my, bx, by;
  for (const GridPoint& m : optimum.local_maxima) {
    (m.on_border ? bx : mx).push_back(m.x);
    (m.on_border ? by : my).push_back(m.y);
    p.labels.push_back({m.x + 0.12 * e.ht, m.y + 0.22 * e.ha,
                        fmt::format("{:.3g}", m.value), kOutline,
                        compact ? 0.7 : 0.85, 0.0});
  }
  if (!mx.empty()) {
    p.series.push_back(marks(mx, my,
                             compact ? "" : "local maximum inside the grid",
                             kMaximum, kOutline, "▲", 1.6 * big));
  }
  if (!bx.empty()) {
    p.series.push_back(
        marks(bx, by,
              compact ? ""
                      : "local maximum on the border (maybe only as the grid "
                        "ends)",
              kBorderMaximum, kOutline, "◆", 1.6 * big));
  }
}

// The error cross of a sub-grid optimum: a bar per interval, capped, NaN
// between the pieces.
void cross_lines(const SubgridOptimum& sub, const MapExtent& e,
                 std::vector<double>& x, std::vector<double>& y) {
  const double ct = 0.08 * e.ht, ca = 0.08 * e.ha;  // half a cap
  auto piece = [&](std::initializer_list<double> px,
                   std::initializer_list<double> py) {
    x.insert(x.end(), px);
    y.insert(y.end(), py);
    x.push_back(kNan);
    y.push_back(kNan);
  };
  if (const auto& t = sub.spread->x) {
    piece({t->ci_low, t->ci_high}, {sub.y, sub.y});
    for (double end : {t->ci_low, t->ci_high})
      piece({end, end}, {sub.y - ca, sub.y + ca});
  }
  if (const auto& a = sub.spread->y) {
    piece({sub.x, sub.x}, {a->ci_low, a->ci_high});
    for (double end : {a->ci_low, a->ci_high})
      piece({sub.x - ct, sub.x + ct}, {end, end});
  }
}

// The sub-grid optimum and, where the bootstrap gave one, its 95 % interval
// as an error cross (a white halo under a black line).
void add_subgrid(Panel& p, const SubgridOptimum& sub, const MapExtent& e,
                 bool compact) {
  const double big = compact ? 0.75 : 1.0;
  const auto& spread = sub.spread;
  const bool cross = spread && (spread->x || spread->y);
  if (cross) {
    std::vector<double> x, y;
    cross_lines(sub, e, x, y);
    p.series.push_back(line_series(x, y, "", kHalo, compact ? 3.5 : 5.0));
    p.series.push_back(line_series(x, y, "", kOutline, compact ? 1.5 : 2.0));
  }
  p.series.push_back(
      marks({sub.x}, {sub.y},
            compact ? ""
                    : fmt::format("sub-grid optimum {} = {:.3g}",
                                  angle_pair(sub.x, sub.y, 1), sub.value),
            kOutline, kHalo, "✚", 1.3 * big));
  if (compact) return;
  // Legend only (no points): the cross, or why there is none.
  if (cross) {
    p.series.push_back(line_series(
        {}, {},
        fmt::format("its 95 % interval ({} bootstraps of the pushes)",
                    spread->resamples),
        kOutline, 2.0));
  } else if (spread && !spread->reason.empty()) {
    Series why;
    why.line = false;
    why.label = "no interval: " + spread->reason;
    p.series.push_back(why);
  }
}

// One heat-map panel of a reward (cell means on map's lattice): the smooth
// surface, every cell, cells without a value, the local maxima, the best
// cell and the sub-grid optimum. `compact` drops the per-item legend (small
// multiples).
Panel heatmap_panel(const RewardMap& map, RewardKind kind, bool compact,
                    std::string* method = nullptr) {
  const RewardOptimum& optimum = map.optimum[index_of(kind)];
  const MapExtent e = extent_of(map);
  std::vector<CellBox> blank;
  Panel p;
  p.polygons = missing_cells(map, kind, e, compact, blank);
  p.raster = surface_raster(map, kind, e, blank, method);
  p.color_bar = ColorBar{reward_units(kind, map.settings), p.raster->map,
                         p.raster->z_min, p.raster->z_max};
  p.x_label = "θ [deg]";
  p.y_label = "α [deg]";
  p.x_range = std::make_pair(e.t0, e.t1);
  p.y_range = std::make_pair(e.a0, e.a1);
  p.x_tick = e.ht;
  p.y_tick = e.ha;
  p.grid = false;

  Series cells;
  for (const RewardCell& c : map.cells) {
    if (!c.reward[index_of(kind)].mean) continue;
    cells.x.push_back(c.theta_deg);
    cells.y.push_back(c.alpha_deg);
  }
  cells.label = compact ? "" : "grid cell (mean over its pushes)";
  cells.color = kCell;
  cells.line = false;
  cells.markers = true;
  cells.dot_px = compact ? 2.5 : 3.5;
  cells.marker_outline = kHalo;
  p.series.push_back(cells);
  add_maxima(p, optimum, e, compact);
  if (optimum.grid) {
    const GridPoint& b = *optimum.grid;
    p.series.push_back(marks(
        {b.x}, {b.y},
        compact
            ? ""
            : fmt::format("best cell {} = {:.3g}{}", angle_pair(b.x, b.y, 0),
                          b.value, b.on_border ? ", on the border" : ""),
        kBest, kOutline, "★", 2.4 * (compact ? 0.75 : 1.0)));
    add_subgrid(p, optimum.subgrid, e, compact);
  }
  p.legend = compact ? LegendPlace::kNone : LegendPlace::kBelow;
  return p;
}

std::string counts_text(const RewardMap& map, RewardKind kind) {
  const long out = map.left_out(kind);
  return fmt::format(
      "{} pushes in {} cells, {} left out{}", map.pushes.size(),
      map.cells.size(), out,
      out > 0 ? fmt::format(" ({} needs {})", reward_names(kind).symbol,
                            reward_names(kind).needs)
              : "");
}

}  // namespace

void plot_reward_heatmap(const std::string& png_path, const RewardMap& map,
                         RewardKind kind, const MapContext& context) {
  std::string method;
  const Panel panel = heatmap_panel(map, kind, false, &method);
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
      a.label = "no R_total (no R_H: pK = [pk1, pk2, pk4] incomplete)";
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
  // The pairs related by definition: δ = V_r · V_r' with the components
  // along V_r', pk1 + pk2 with its terms.
  std::string built;
  for (const auto& [a, b] : columns.by_construction) {
    built += fmt::format("{}{} with {}", built.empty() ? "" : ", ",
                         columns.symbols[a], columns.symbols[b]);
  }
  m.subtitle = fmt::format(
      "{} pushes; Pearson r over each pair's complete rows; |r| ≥ 0.8 "
      "framed red with its least-squares line{}{}",
      pushes, constant.empty() ? "" : "; constant, left out: " + constant,
      built.empty() ? ""
                    : "\ngrey, hatched, never highlighted: related by "
                      "construction (δ = V_r · V_r', pk1 + pk2), no finding: " +
                          built);
  m.labels = columns.labels;
  m.by_construction = columns.by_construction;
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
          "than one cell); ★ best R_H cell, ▲ R_H local maxima (◆ on the "
          "grid's border), ✚ sub-grid optimum, hatched: no R_H (dark) or no "
          "push (light); titles: best R_total cell\n{}",
          moved, n - 1, far, context.settings));
  // One colour scale for every member, so that the panels compare; a
  // member whose values vary over little of it says so in its panel.
  std::vector<Panel> panels;
  std::vector<std::pair<double, double>> own;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const SensitivityResult& r : results) {
    panels.push_back(heatmap_panel(r.map, RewardKind::kHaptic, true));
    own.push_back(finite_range(panels.back().raster->z));
    lo = std::min(lo, own.back().first);
    hi = std::max(hi, own.back().second);
  }
  if (!(hi > lo)) lo -= 0.5, hi += 0.5;
  fig.set_shared_color_bar(
      ColorBar{"R_H [1], one scale for every panel", viridis(), lo, hi});
  for (int i = 0; i < n; ++i) {
    const SensitivityResult& r = results[i];
    Panel& p = panels[i];
    const auto [a, b] = own[i];
    const auto& cb = r.map.optimum[index_of(RewardKind::kCombined)].grid;
    p.title = fmt::format("{} → best {}{}", r.member.description,
                          cb ? cell_text(cb->x, cb->y) : "—",
                          r.combined_moved ? " moved" : "");
    if (b > a && b - a < kFlatOnSharedScale * (hi - lo)) {
      // In the white band above the cells, where the surface ends.
      p.labels.push_back(
          {(p.x_range->first + p.x_range->second) / 2,
           p.y_range->second - 0.3 * (p.y_tick > 0 ? p.y_tick : 1),
           fmt::format("R_H {:.3g} to {:.3g} only: flat on the "
                       "shared scale",
                       a, b),
           kOutline, 0.8, 0.5});
    }
    p.raster->z_min = lo;
    p.raster->z_max = hi;
    p.color_bar.reset();
    fig.draw(i, p);
  }
  fig.finish();
}

}  // namespace pushlab
