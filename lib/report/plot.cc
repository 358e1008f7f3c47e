#include "pushlab/report/plot.h"

#include <fmt/format.h>
#include <plplot/plstream.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "pushlab/io/output_dir.h"
#include "pushlab/report/plot_style.h"

namespace pushlab {

Series line_series(std::vector<double> x, std::vector<double> y,
                   std::string label, Color color, double width,
                   int line_style) {
  Series s;
  s.x = std::move(x);
  s.y = std::move(y);
  s.label = std::move(label);
  s.color = color;
  s.width = width;
  s.line_style = line_style;
  return s;
}

Series dot_series(std::vector<double> x, std::vector<double> y,
                  std::string label, Color color, double dot_px) {
  Series s = line_series(std::move(x), std::move(y), std::move(label), color);
  s.line = false;
  s.markers = true;
  s.dot_px = dot_px;
  return s;
}
namespace {

using plot_detail::escape;

// Page layout, as fractions of the page (normalised device coordinates).
constexpr double kTitleBand = 0.085;
constexpr double kLeft = 0.075, kRight = 0.015;
constexpr double kBottom = 0.075, kBottomBare = 0.025, kTop = 0.045;
// Room right of a panel for a legend placed outside it, for a colour bar,
// and under it for a legend below.
constexpr double kLegendBand = 0.19;
constexpr double kColorBarBand = 0.13;
constexpr double kLegendBelowBand = 0.02, kLegendRow = 0.032;
// A legend below a panel has this many entries a row.
constexpr int kLegendBelowColumns = 2;
// cmap0 slot reserved for colours that need no legend entry (set_rgb).
constexpr int kScratchColor = 63;

std::pair<double, double> padded(double lo, double hi, double pad) {
  if (!(hi > lo)) {
    const double d = lo == 0 ? 1.0 : std::fabs(lo) * 0.1;
    return {lo - d, hi + d};
  }
  const double d = (hi - lo) * pad;
  return {lo - d, hi + d};
}

}  // namespace

Color palette_color(int index) {
  static const Color tab10[] = {
      {31, 119, 180},  {255, 127, 14}, {44, 160, 44},   {214, 39, 40},
      {148, 103, 189}, {140, 86, 75},  {227, 119, 194}, {127, 127, 127},
      {188, 189, 34},  {23, 190, 207}};
  return tab10[((index % 10) + 10) % 10];
}

Color with_alpha(Color color, double alpha) {
  color.alpha = alpha;
  return color;
}

Figure::Figure(const std::string& png_path, int width_px, int height_px,
               int rows, int cols)
    : pls_(std::make_unique<plstream>()),
      png_path_(png_path),
      pixels_(static_cast<size_t>(width_px) * height_px * 3, 255),
      width_px_(width_px),
      height_px_(height_px),
      rows_(rows),
      cols_(cols),
      text_(plot_detail::kText) {
  // Cairo draws into memory and the PNG is encoded here: pngcairo's own
  // writer compresses at zlib's default level, which took most of the time
  // of a figure; fast compression gives the same pixels at a fraction of it.
  pls_->sdev("memcairo");
  pls_->spage(90, 90, width_px, height_px, 0, 0);
  pls_->smem(width_px, height_px, pixels_.data());
  pls_->scolbg(255, 255, 255);
  pls_->scmap0n(64);
  // Index 0 is the background, 1 the axes and text.
  colors_ = {{255, 255, 255, 1.0}, {0, 0, 0, 1.0}};
  pls_->init();
  pls_->scol0a(1, 0, 0, 0, 1.0);
  pls_->adv(0);
}

Figure::~Figure() {
  try {
    finish();
  } catch (...) {
    // A destructor must not throw; finish() reports failures when called.
  }
}

void Figure::finish() {
  if (!pls_) return;
  pls_.reset();  // plend: memcairo copies the picture into pixels_
  cv::Mat rgb(height_px_, width_px_, CV_8UC3, pixels_.data());
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  // Level 1 with the RLE strategy: plots are mostly flat colour.
  const std::vector<int> params{cv::IMWRITE_PNG_COMPRESSION, 1,
                                cv::IMWRITE_PNG_STRATEGY,
                                cv::IMWRITE_PNG_STRATEGY_RLE};
  // Encoded here and written with a check: cv::imwrite leaves a cut file
  // under a full disk and reports success.
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", bgr, png, params)) {
    throw std::runtime_error("cannot encode " + png_path_);
  }
  std::ofstream out(png_path_, std::ios::binary);
  out.write(reinterpret_cast<const char*>(png.data()),
            static_cast<std::streamsize>(png.size()));
  out.close();
  if (!out) {
    throw OutputError(
        fmt::format("{}: cannot write ({})", png_path_, std::strerror(errno)));
  }
  pixels_ = {};
}

void Figure::set_text_scale(double scale) {
  text_ = plot_detail::kText * scale;
  if (pls_) pls_->schr(0, text_ * 0.9);
}

int Figure::color_index(const Color& color) {
  for (size_t i = 0; i < colors_.size(); ++i) {
    const Color& e = colors_[i];
    if (e.r == color.r && e.g == color.g && e.b == color.b &&
        e.alpha == color.alpha) {
      return static_cast<int>(i);
    }
  }
  if (colors_.size() >= kScratchColor) return 1;  // out of slots: black
  colors_.push_back(color);
  const int index = static_cast<int>(colors_.size()) - 1;
  pls_->scol0a(index, color.r, color.g, color.b, color.alpha);
  return index;
}

void Figure::set_color(const Color& color) { pls_->col0(color_index(color)); }

void Figure::set_rgb(const Color& color) {
  // Drawing is immediate, so reusing one slot recolours nothing drawn.
  pls_->scol0a(kScratchColor, color.r, color.g, color.b, color.alpha);
  pls_->col0(kScratchColor);
}

void Figure::set_shared_color_bar(const ColorBar& bar) {
  if (!pls_) throw std::logic_error("Figure: drawing after finish()");
  shared_bar_band_ = kColorBarBand * band_scale();
  // As tall as the grid of cells; draw_color_bar puts it right of `grid`.
  Viewport grid;
  grid.x0 = 0;
  grid.x1 = 1 - shared_bar_band_;
  grid.y0 = kBottom;
  grid.y1 = 1 - kTitleBand - kTop;
  pls_->schr(0, text_ * 0.9);
  draw_color_bar(grid, bar);
}

void Figure::set_title(const std::string& title, const std::string& subtitle) {
  if (!pls_) throw std::logic_error("Figure: drawing after finish()");
  has_title_ = true;
  pls_->vpor(0, 1, 0, 1);
  pls_->wind(0, 1, 0, 1);
  pls_->col0(1);
  const size_t br = subtitle.find('\n');
  const std::string first = subtitle.substr(0, br);
  const std::string second =
      br == std::string::npos ? "" : subtitle.substr(br + 1);
  pls_->schr(0, text_ * 1.35);
  const double y = subtitle.empty() ? 1 - kTitleBand * 0.5
                   : second.empty() ? 1 - kTitleBand * 0.38
                                    : 1 - kTitleBand * 0.3;
  pls_->ptex(0.5, y, 1, 0, 0.5, escape(title).c_str());
  if (second.empty() && !first.empty()) {
    pls_->schr(0, text_ * 0.95);
    pls_->ptex(0.5, 1 - kTitleBand * 0.82, 1, 0, 0.5, escape(first).c_str());
  } else if (!second.empty()) {
    pls_->schr(0, text_ * 0.85);
    pls_->ptex(0.5, 1 - kTitleBand * 0.64, 1, 0, 0.5, escape(first).c_str());
    pls_->ptex(0.5, 1 - kTitleBand * 0.9, 1, 0, 0.5, escape(second).c_str());
  }
  pls_->schr(0, text_ * 1.0);
}

void Figure::text(double x, double y, const std::string& text, double scale,
                  double angle_deg, double just, Color color) {
  if (!pls_) throw std::logic_error("Figure: drawing after finish()");
  pls_->vpor(0, 1, 0, 1);
  pls_->wind(0, 1, 0, 1);
  set_rgb(color);
  pls_->schr(0, text_ * scale);
  // plptex's direction is in world units; the page's aspect ratio turns it
  // back into the requested angle on screen.
  const double a = angle_deg * M_PI / 180.0;
  const double aspect = static_cast<double>(width_px_) / height_px_;
  pls_->ptex(x, y, std::cos(a), std::sin(a) * aspect, just,
             escape(text).c_str());
  pls_->schr(0, text_ * 0.9);
}

Viewport Figure::cell_box(int index, bool title, bool x_labels,
                          bool legend_right, int legend_rows,
                          bool color_bar) const {
  const int row = index / cols_, col = index % cols_;
  const double top_all = 1 - kTitleBand;
  const double cell_h = top_all / rows_,
               cell_w = (1.0 - shared_bar_band_) / cols_;
  const double h = band_scale();
  Viewport v;
  v.x0 = col * cell_w + kLeft * h;
  v.x1 = (col + 1) * cell_w - (legend_right ? kLegendBand : kRight) * h -
         (color_bar ? kColorBarBand : 0.0) * h;
  const double cell_top = top_all - row * cell_h;
  v.y1 = cell_top - (title ? kTop : 0.015);
  v.y0 = cell_top - cell_h + (x_labels ? kBottom : kBottomBare) +
         (legend_rows > 0 ? kLegendBelowBand + kLegendRow * legend_rows : 0.0);
  return v;
}

void Figure::draw(int index, const Panel& panel) {
  if (!pls_) throw std::logic_error("Figure: drawing after finish()");
  const int below = panel.legend == LegendPlace::kBelow
                        ? (static_cast<int>(legend_entries(panel).size()) +
                           kLegendBelowColumns - 1) /
                              kLegendBelowColumns
                        : 0;
  draw_at(cell_box(index, !panel.title.empty(), panel.show_x_labels,
                   panel.legend == LegendPlace::kOutsideRight, below,
                   panel.color_bar.has_value()),
          panel);
}

namespace {

// The world window {x0, x1, y0, y1}: the panel's ranges where given, else
// the data limits of every finite point, reference line and the raster.
std::array<double, 4> world_window(const Panel& panel) {
  double xl = std::numeric_limits<double>::infinity(), xh = -xl, yl = xl,
         yh = -xl;
  for (const Series& s : panel.series) {
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      // With a fixed x range only the visible points set the y range.
      if (panel.x_range &&
          (s.x[i] < panel.x_range->first || s.x[i] > panel.x_range->second)) {
        continue;
      }
      xl = std::min(xl, s.x[i]);
      xh = std::max(xh, s.x[i]);
      yl = std::min(yl, s.y[i]);
      yh = std::max(yh, s.y[i]);
    }
  }
  for (const RefLine& l : panel.lines) {
    (l.vertical ? xl : yl) = std::min(l.vertical ? xl : yl, l.value);
    (l.vertical ? xh : yh) = std::max(l.vertical ? xh : yh, l.value);
  }
  if (panel.raster) {
    xl = std::min(xl, panel.raster->x0);
    xh = std::max(xh, panel.raster->x1);
    yl = std::min(yl, panel.raster->y0);
    yh = std::max(yh, panel.raster->y1);
  }
  if (!std::isfinite(xl)) xl = 0, xh = 1;
  if (!std::isfinite(yl)) yl = 0, yh = 1;
  const auto [wx0, wx1] = panel.x_range ? *panel.x_range : padded(xl, xh, 0.0);
  const auto [wy0, wy1] = panel.y_range ? *panel.y_range : padded(yl, yh, 0.08);
  return {wx0, wx1, wy0, wy1};
}

}  // namespace

void Figure::draw_at(const Viewport& box, const Panel& panel) {
  if (!pls_) throw std::logic_error("Figure: drawing after finish()");
  const std::array<double, 4> window = world_window(panel);
  pls_->schr(0, text_ * 0.9);
  pls_->vpor(box.x0, box.x1, box.y0, box.y1);
  pls_->wind(window[0], window[1], window[2], window[3]);

  draw_underlay(panel, window);
  draw_ref_lines(panel.lines, window);
  for (const Series& s : panel.series) draw_series(s, box, window);
  for (const Label& l : panel.labels) {
    set_rgb(l.color);
    pls_->schr(0, text_ * 0.9 * l.scale);
    pls_->ptex(l.x, l.y, 1, 0, l.just, escape(l.text).c_str());
  }
  draw_axes(panel, window);
  draw_panel_extras(box, window, panel.title, panel.color_bar,
                    legend_entries(panel), panel.legend);
}

void Figure::draw_underlay(const Panel& panel,
                           const std::array<double, 4>& window) {
  const auto [wx0, wx1, wy0, wy1] = window;
  if (panel.raster) draw_raster(*panel.raster);
  for (const Span& s : panel.spans) {
    const double a = std::max(s.x0, wx0), b = std::min(s.x1, wx1);
    if (!(b > a)) continue;
    const PLFLT px[4] = {a, b, b, a};
    const PLFLT py[4] = {wy0, wy0, wy1, wy1};
    set_color(s.color);
    pls_->fill(4, px, py);
  }
  if (panel.grid) {
    // Light grid under the data.
    set_color({210, 210, 210, 1.0});
    pls_->width(0.5);
    pls_->box("g", panel.x_tick, 0, "g", panel.y_tick, 0);
  }
  for (const Polygon& p : panel.polygons) {
    const size_t n = std::min(p.x.size(), p.y.size());
    if (n < 2) continue;
    if (p.fill && n >= 3) {
      set_rgb(*p.fill);
      pls_->fill(static_cast<PLINT>(n), p.x.data(), p.y.data());
    }
    if (p.hatch > 0 && n >= 3) {
      set_rgb(p.hatch_color);
      pls_->width(0.8);
      pls_->psty(p.hatch);
      pls_->fill(static_cast<PLINT>(n), p.x.data(), p.y.data());
      pls_->psty(0);
    }
    if (p.edge) {
      set_rgb(*p.edge);
      pls_->width(p.width);
      std::vector<PLFLT> ex(p.x.begin(), p.x.begin() + n),
          ey(p.y.begin(), p.y.begin() + n);
      ex.push_back(p.x[0]);
      ey.push_back(p.y[0]);
      pls_->line(static_cast<PLINT>(ex.size()), ex.data(), ey.data());
    }
  }
}

void Figure::draw_ref_lines(const std::vector<RefLine>& lines,
                            const std::array<double, 4>& window) {
  const auto [wx0, wx1, wy0, wy1] = window;
  for (const RefLine& l : lines) {
    set_color(l.color);
    pls_->lsty(l.line_style);
    pls_->width(1.2);
    if (l.vertical) {
      pls_->join(l.value, wy0, l.value, wy1);
    } else {
      pls_->join(wx0, l.value, wx1, l.value);
    }
  }
}

void Figure::draw_series(const Series& series, const Viewport& box,
                         const std::array<double, 4>& window) {
  const auto [wx0, wx1, wy0, wy1] = window;
  set_color(series.color);
  pls_->width(series.width);
  pls_->lsty(series.line_style);
  if (series.line) draw_polyline(series.x, series.y);
  if (series.markers && series.dot_px > 0) {
    if (series.marker_outline) {
      draw_dots(series.x, series.y, series.dot_px + 1.2, *series.marker_outline,
                box, wx0, wx1, wy0, wy1);
    }
    draw_dots(series.x, series.y, series.dot_px, series.color, box, wx0, wx1,
              wy0, wy1);
  } else if (series.markers) {
    draw_glyph_markers(series);
  }
}

void Figure::draw_polyline(const std::vector<double>& x,
                           const std::vector<double>& y) {
  const size_t n = std::min(x.size(), y.size());
  // One polyline per run of finite points.
  std::vector<PLFLT> rx, ry;
  auto flush = [&] {
    if (rx.size() >= 2) {
      pls_->line(static_cast<PLINT>(rx.size()), rx.data(), ry.data());
    }
    rx.clear();
    ry.clear();
  };
  for (size_t i = 0; i < n; ++i) {
    if (std::isfinite(x[i]) && std::isfinite(y[i])) {
      rx.push_back(x[i]);
      ry.push_back(y[i]);
    } else {
      flush();
    }
  }
  flush();
}

void Figure::draw_glyph_markers(const Series& series) {
  const size_t n = std::min(series.x.size(), series.y.size());
  std::vector<PLFLT> mx, my;
  for (size_t i = 0; i < n; ++i) {
    if (std::isfinite(series.x[i]) && std::isfinite(series.y[i])) {
      mx.push_back(series.x[i]);
      my.push_back(series.y[i]);
    }
  }
  if (!mx.empty() && series.marker_outline) {
    set_rgb(*series.marker_outline);
    pls_->schr(0, text_ * 0.9 * series.marker_scale * 1.35);
    pls_->string(static_cast<PLINT>(mx.size()), mx.data(), my.data(),
                 series.marker.c_str());
    set_color(series.color);
  }
  pls_->schr(0, text_ * 0.9 * series.marker_scale);
  if (!mx.empty()) {
    pls_->string(static_cast<PLINT>(mx.size()), mx.data(), my.data(),
                 series.marker.c_str());
  }
  pls_->schr(0, text_ * 0.9);
}

void Figure::draw_axes(const Panel& panel,
                       const std::array<double, 4>& window) {
  const auto [wx0, wx1, wy0, wy1] = window;
  pls_->schr(0, text_ * 0.9);
  pls_->lsty(1);
  pls_->col0(1);
  pls_->width(1.0);
  const std::string minor = panel.minor_ticks ? "s" : "";
  const std::string xopt = (panel.show_x_labels ? "bcnt" : "bct") + minor;
  const std::string yopt = (panel.show_y_labels ? "bcntv" : "bct") + minor;
  pls_->box(xopt.c_str(), panel.x_tick, 0, yopt.c_str(), panel.y_tick, 0);
  if (panel.frame_color) {
    set_rgb(*panel.frame_color);
    pls_->width(panel.frame_width);
    const PLFLT fx[5] = {wx0, wx1, wx1, wx0, wx0};
    const PLFLT fy[5] = {wy0, wy0, wy1, wy1, wy0};
    pls_->line(5, fx, fy);
    pls_->width(1.0);
    pls_->col0(1);
  }
  if (panel.show_x_labels && !panel.x_label.empty()) {
    pls_->mtex("b", 2.6, 0.5, 0.5, escape(panel.x_label).c_str());
  }
  if (panel.show_y_labels && !panel.y_label.empty()) {
    pls_->mtex("l", 5.2, 0.5, 0.5, escape(panel.y_label).c_str());
  }
}

void Figure::draw_panel_extras(const Viewport& box,
                               const std::array<double, 4>& window,
                               const std::string& title,
                               const std::optional<ColorBar>& color_bar,
                               const std::vector<LegendEntry>& legend,
                               LegendPlace place) {
  pls_->width(1.0);
  pls_->col0(1);
  if (!title.empty()) {
    pls_->schr(0, text_ * 1.0);
    pls_->mtex("t", 0.8, 0.0, 0.0, escape(title).c_str());
  }
  pls_->schr(0, text_ * 0.9);
  if (color_bar) {
    draw_color_bar(box, *color_bar);
    // Back to the panel for the legend, which is placed relative to it.
    pls_->vpor(box.x0, box.x1, box.y0, box.y1);
    pls_->wind(window[0], window[1], window[2], window[3]);
  }
  draw_legend(legend, place);
}

std::vector<Figure::LegendEntry> Figure::legend_entries(
    const Panel& panel) const {
  // Series, then distinct span and polygon labels, then labelled lines.
  std::vector<LegendEntry> entries;
  for (const Series& s : panel.series) {
    if (s.label.empty()) continue;
    // Neither line nor markers: a line of text only.
    const int o = s.line || s.markers ? (s.line ? PL_LEGEND_LINE : 0) |
                                            (s.markers ? PL_LEGEND_SYMBOL : 0)
                                      : PL_LEGEND_NONE;
    entries.push_back({o, s.label, s.color, s.line_style, s.width,
                       s.dot_px > 0 ? "●" : s.marker});
  }
  std::vector<std::string> box_labels;
  auto first = [&box_labels](const std::string& label) {
    if (label.empty() || std::find(box_labels.begin(), box_labels.end(),
                                   label) != box_labels.end()) {
      return false;
    }
    box_labels.push_back(label);
    return true;
  };
  for (const Span& s : panel.spans) {
    if (first(s.label))
      entries.push_back({PL_LEGEND_COLOR_BOX, s.label, s.color, 1, 1, ""});
  }
  for (const Polygon& p : panel.polygons) {
    if (!first(p.label)) continue;
    // A hatched box shows its pattern; a plain one its fill.
    entries.push_back(
        {PL_LEGEND_COLOR_BOX, p.label,
         p.hatch > 0 ? p.hatch_color : p.fill.value_or(Color{128, 128, 128}), 1,
         1, "", p.hatch});
  }
  for (const RefLine& l : panel.lines) {
    if (l.label.empty()) continue;
    entries.push_back(
        {PL_LEGEND_LINE, l.label, l.color, l.line_style, 1.2, ""});
  }
  return entries;
}

void Figure::draw_legend(const std::vector<LegendEntry>& entries,
                         LegendPlace place) {
  if (place == LegendPlace::kNone || entries.empty()) return;
  std::vector<PLINT> opt, text_colors, box_colors, box_patterns, line_colors,
      line_styles, symbol_colors, symbol_numbers;
  std::vector<PLFLT> box_scales, box_widths, line_widths, symbol_scales;
  std::vector<std::string> texts, symbols;
  for (const LegendEntry& e : entries) {
    const int color = color_index(e.color);
    opt.push_back(e.options);
    texts.push_back(escape(e.text));
    text_colors.push_back(1);
    box_colors.push_back(color);
    box_patterns.push_back(e.pattern);
    box_scales.push_back(0.8);
    box_widths.push_back(1);
    line_colors.push_back(color);
    line_styles.push_back(e.line_style);
    line_widths.push_back(e.width);
    symbol_colors.push_back(color);
    symbol_scales.push_back(text_ * 0.8);
    symbol_numbers.push_back(1);
    symbols.push_back(e.symbol);
  }
  std::vector<const char*> text_ptrs, symbol_ptrs;
  for (const auto& t : texts) text_ptrs.push_back(t.c_str());
  for (const auto& s : symbols) symbol_ptrs.push_back(s.c_str());
  PLINT position = PL_POSITION_INSIDE;
  PLFLT x = 0.01, y = 0.02;
  PLINT rows = 0, columns = 0;
  switch (place) {
    case LegendPlace::kTopRight:
      position |= PL_POSITION_TOP | PL_POSITION_RIGHT;
      break;
    case LegendPlace::kTopLeft:
      position |= PL_POSITION_TOP | PL_POSITION_LEFT;
      break;
    case LegendPlace::kOutsideRight:
      position = PL_POSITION_OUTSIDE | PL_POSITION_RIGHT;
      y = 0.0;
      break;
    case LegendPlace::kBelow: {
      // Under the x label, all entries in one row.
      position = PL_POSITION_OUTSIDE | PL_POSITION_BOTTOM;
      x = 0.0;
      PLFLT vx0, vx1, vy0, vy1;
      pls_->gvpd(vx0, vx1, vy0, vy1);
      y = (kBottom * 0.95) / (vy1 - vy0);
      columns = std::min<PLINT>(kLegendBelowColumns,
                                static_cast<PLINT>(entries.size()));
      rows = (static_cast<PLINT>(entries.size()) + columns - 1) / columns;
      break;
    }
    case LegendPlace::kBottomRight:
      position |= PL_POSITION_BOTTOM | PL_POSITION_RIGHT;
      break;
    default:
      position |= PL_POSITION_BOTTOM | PL_POSITION_LEFT;
      break;
  }
  PLFLT w = 0, h = 0;
  pls_->schr(0, text_ * 0.85);
  pls_->legend(&w, &h,
               PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX |
                   (columns > 0 ? PL_LEGEND_ROW_MAJOR : 0),
               position, x, y, 0.04, 0, 1, 1, rows, columns,
               static_cast<PLINT>(opt.size()), opt.data(), 1.0, text_ * 0.85,
               2.0, 0.0, text_colors.data(), text_ptrs.data(),
               box_colors.data(), box_patterns.data(), box_scales.data(),
               box_widths.data(), line_colors.data(), line_styles.data(),
               line_widths.data(), symbol_colors.data(), symbol_scales.data(),
               symbol_numbers.data(), symbol_ptrs.data());
  pls_->schr(0, text_ * 0.9);
}

}  // namespace pushlab
