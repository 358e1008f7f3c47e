#include "pushlab/report/scatter_matrix.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "pushlab/report/plot.h"
#include "pushlab/stats/correlation.h"

namespace pushlab {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
// Beyond this many points a scatter is drawn as a density raster: the same
// picture, at a cost that does not grow with the number of pushes (a dot
// costs ~10 us in cairo, a raster of 40 x 40 bins ~2.5 ms).
constexpr size_t kMaxDots = 400;
constexpr int kDensityBins = 40;
const Color kHighlight{214, 39, 40};
const Color kPoints{31, 119, 180};
const Color kBuilt{120, 120, 120};  // by construction

std::pair<double, double> range_of(const std::vector<double>& v) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double x : v) {
    if (std::isnan(x)) continue;
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  if (!std::isfinite(lo)) return {0, 1};
  const double pad =
      hi > lo ? 0.07 * (hi - lo) : (lo == 0 ? 1 : 0.1 * std::fabs(lo));
  return {lo - pad, hi + pad};
}

// A 1-2-5 step giving about four ticks over the range: PLplot's own choice
// crowds the labels of panels this small.
double tick_step(const std::pair<double, double>& r) {
  const double raw = (r.second - r.first) / 4;
  if (!(raw > 0)) return 0;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (raw <= m * decade) return m * decade;
  }
  return 10 * decade;
}

Panel base_panel(const std::pair<double, double>& xr,
                 const std::pair<double, double>& yr) {
  Panel p;
  p.x_range = xr;
  p.y_range = yr;
  p.x_tick = tick_step(xr);
  p.y_tick = tick_step(yr);
  p.legend = LegendPlace::kNone;
  p.show_x_labels = false;
  p.show_y_labels = false;
  p.minor_ticks = false;
  return p;
}

bool listed(const std::vector<std::pair<size_t, size_t>>& pairs, size_t a,
            size_t b) {
  for (const auto& [u, v] : pairs) {
    if ((u == a && v == b) || (u == b && v == a)) return true;
  }
  return false;
}

void add_scatter(Panel& p, const std::vector<double>& x,
                 const std::vector<double>& y, const Color& color) {
  std::vector<double> px, py;
  for (size_t i = 0; i < x.size(); ++i) {
    if (std::isnan(x[i]) || std::isnan(y[i])) continue;
    px.push_back(x[i]);
    py.push_back(y[i]);
  }
  if (px.size() <= kMaxDots) {
    Series s;
    s.x = std::move(px);
    s.y = std::move(py);
    s.color = color;
    s.line = false;
    s.markers = true;
    s.dot_px = 2.6;
    p.series.push_back(std::move(s));
    return;
  }
  Raster r;
  r.nx = r.ny = kDensityBins;
  r.x0 = p.x_range->first;
  r.x1 = p.x_range->second;
  r.y0 = p.y_range->first;
  r.y1 = p.y_range->second;
  std::vector<double> counts(kDensityBins * kDensityBins, 0);
  for (size_t i = 0; i < px.size(); ++i) {
    const int ix = std::clamp(
        static_cast<int>((px[i] - r.x0) / (r.x1 - r.x0) * kDensityBins), 0,
        kDensityBins - 1);
    const int iy = std::clamp(
        static_cast<int>((py[i] - r.y0) / (r.y1 - r.y0) * kDensityBins), 0,
        kDensityBins - 1);
    counts[iy * kDensityBins + ix] += 1;
  }
  double top = 1;
  for (double& c : counts) {
    // Log density, so single points stay visible next to dense clusters.
    c = c > 0 ? std::log10(c) + 1 : kNan;
    if (!std::isnan(c)) top = std::max(top, c);
  }
  r.z = std::move(counts);
  r.map.stops = {{158, 202, 225}, {49, 130, 189}, {8, 48, 107}};
  r.z_min = 1;
  r.z_max = top;
  p.raster = std::move(r);
}

void add_histogram(Panel& p, const std::vector<double>& v) {
  constexpr int kBins = 20;
  const double lo = p.x_range->first, hi = p.x_range->second;
  std::vector<double> counts(kBins, 0);
  double top = 0;
  for (double x : v) {
    if (std::isnan(x)) continue;
    const int b = std::clamp(static_cast<int>((x - lo) / (hi - lo) * kBins), 0,
                             kBins - 1);
    top = std::max(top, ++counts[b]);
  }
  p.y_range = std::pair<double, double>{0, top > 0 ? top * 1.15 : 1};
  p.y_tick = tick_step(*p.y_range);
  for (int b = 0; b < kBins; ++b) {
    if (counts[b] == 0) continue;
    const double a = lo + (hi - lo) * b / kBins,
                 c = lo + (hi - lo) * (b + 1) / kBins;
    Polygon bar;
    bar.x = {a, c, c, a};
    bar.y = {0, 0, counts[b], counts[b]};
    bar.fill = Color{150, 150, 150};
    bar.edge = Color{90, 90, 90};
    bar.width = 0.5;
    p.polygons.push_back(std::move(bar));
  }
}

// NaN: undefined (a constant column, or fewer than 2 complete pairs).
std::string r_text(double r) {
  return std::isnan(r) ? "r: —" : fmt::format("r = {:.2f}", r);
}

// Below the diagonal: the pair's points, r, and a highlighted pair's line.
void add_lower_cell(Panel& p, const ScatterMatrix& m, size_t row, size_t col,
                    double r, bool strong, bool built) {
  const auto& xr = *p.x_range;
  const auto& yr = *p.y_range;
  add_scatter(p, m.columns[col], m.columns[row], built ? kBuilt : kPoints);
  if (strong) {
    if (const auto line = least_squares_line(m.columns[col], m.columns[row])) {
      Series s;
      s.x = {xr.first, xr.second};
      s.y = {line->intercept + line->slope * s.x[0],
             line->intercept + line->slope * s.x[1]};
      s.color = kHighlight;
      s.width = 2.0;
      p.series.push_back(s);
    }
  }
  const double lx = xr.first + 0.04 * (xr.second - xr.first);
  const double ly = yr.second - 0.12 * (yr.second - yr.first);
  p.labels.push_back({lx, ly, r_text(r),
                      strong  ? kHighlight
                      : built ? Color{90, 90, 90}
                              : Color{40, 40, 40},
                      1.0, 0.0});
  if (built) {
    p.labels.push_back({lx, ly - 0.12 * (yr.second - yr.first),
                        "by construction", Color{70, 70, 70}, 0.8, 0.0});
  }
}

// Above the diagonal: r itself, large, on its colour; a pair related by
// construction on a hatched grey tile instead, its r small.
void add_upper_cell(Panel& p, double r, long pairs, bool strong, bool built) {
  p.grid = false;
  const auto [x0, x1] = *p.x_range;
  const auto [y0, y1] = *p.y_range;
  const double xm = (x0 + x1) / 2;
  Polygon tile;
  tile.x = {x0, x1, x1, x0};
  tile.y = {y0, y0, y1, y1};
  if (built) {
    tile.fill = Color{235, 235, 235};
    tile.hatch = 3;
    tile.hatch_color = Color{200, 200, 200};
  } else {
    tile.fill =
        std::isnan(r) ? Color{235, 235, 235} : blue_white_red().at((r + 1) / 2);
  }
  p.polygons.push_back(tile);
  p.labels.push_back({xm, (y0 + y1) / 2 - 0.05 * (y1 - y0),
                      std::isnan(r) ? "—" : fmt::format("{:.2f}", r),
                      strong  ? Color{0, 0, 0}
                      : built ? Color{110, 110, 110}
                              : Color{60, 60, 60},
                      strong ? 2.0 : (built ? 1.2 : 1.5), 0.5});
  if (built) {
    p.labels.push_back({xm, y0 + 0.7 * (y1 - y0), "by construction",
                        Color{70, 70, 70}, 0.8, 0.5});
  }
  p.labels.push_back({xm, y0 + 0.12 * (y1 - y0), fmt::format("n = {}", pairs),
                      Color{80, 80, 80}, 0.7, 0.5});
}

}  // namespace

void plot_scatter_matrix(const std::string& png_path, const ScatterMatrix& m) {
  const size_t k = m.columns.size();
  const CorrelationMatrix c = correlation_matrix(m.columns);
  std::vector<std::pair<double, double>> ranges;
  for (const auto& col : m.columns) ranges.push_back(range_of(col));

  Figure fig(png_path, m.size_px, m.size_px);
  // Text sized for the panels, not the page (PLplot scales it with both).
  fig.set_text_scale(std::clamp(1000.0 / m.size_px, 0.45, 1.0));
  fig.set_title(m.title, m.subtitle);
  // The matrix fills the page under the title, room left and below for the
  // variable names and tick labels.
  const double left = 0.085, right = 0.012, bottom = 0.07, top = 0.1;
  const double cw = (1 - left - right) / k, ch = (1 - bottom - top) / k;
  const double gap = std::min(cw, ch) * 0.06;
  for (size_t row = 0; row < k; ++row) {
    for (size_t col = 0; col < k; ++col) {
      Viewport box;
      box.x0 = left + col * cw + gap / 2;
      box.x1 = left + (col + 1) * cw - gap / 2;
      box.y1 = 1 - top - row * ch - gap / 2;
      box.y0 = 1 - top - (row + 1) * ch + gap / 2;
      Panel p = base_panel(ranges[col], ranges[row]);
      p.show_x_labels = row + 1 == k;
      p.show_y_labels = col == 0 && row != 0;
      const double r = c.correlation(row, col);
      const bool built = row != col && listed(m.by_construction, row, col);
      const bool strong = row != col && !built && std::fabs(r) >= m.highlight;
      if (strong || built) {
        p.frame_color = strong ? kHighlight : kBuilt;
        p.frame_width = strong ? 3.0 : 2.0;
      }
      if (row == col) {
        add_histogram(p, m.columns[col]);
        p.grid = false;
      } else if (row > col) {
        add_lower_cell(p, m, row, col, r, strong, built);
      } else {
        add_upper_cell(p, r, c.pairs(row, col), strong, built);
      }
      fig.draw_at(box, p);
    }
  }
  // Variable names: under the bottom row and left of the first column.
  for (size_t i = 0; i < k; ++i) {
    fig.text(left + (i + 0.5) * cw, bottom * 0.3, m.labels[i], 1.0);
    fig.text(left * 0.25, 1 - top - (i + 0.5) * ch, m.labels[i], 1.0, 90);
  }
  fig.finish();
}

}  // namespace pushlab
