#include "report/plot.h"

#include <plplot/plstream.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pushlab {
namespace {

// PLplot reads '#' as its escape character.
std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    out += c;
    if (c == '#') out += '#';
  }
  return out;
}

// Page layout, as fractions of the page (normalised device coordinates).
constexpr double kTitleBand = 0.085;
constexpr double kLeft = 0.075, kRight = 0.015;
constexpr double kBottom = 0.075, kBottomBare = 0.025, kTop = 0.045;
// Room right of a panel for a legend placed outside it.
constexpr double kLegendBand = 0.19;
// PLplot's default character height is large for a screen-sized PNG.
constexpr double kText = 0.62;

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

Color with_alpha(Color c, double alpha) {
  c.alpha = alpha;
  return c;
}

Figure::Figure(const std::string& png_path, int width_px, int height_px,
               int rows, int cols)
    : pls_(std::make_unique<plstream>()), rows_(rows), cols_(cols) {
  pls_->sdev("pngcairo");
  pls_->sfnam(png_path.c_str());
  pls_->spage(90, 90, width_px, height_px, 0, 0);
  pls_->scolbg(255, 255, 255);
  pls_->scmap0n(64);
  // Index 0 is the background, 1 the axes and text.
  colors_ = {{255, 255, 255, 1.0}, {0, 0, 0, 1.0}};
  pls_->init();
  pls_->scol0a(1, 0, 0, 0, 1.0);
  pls_->adv(0);
}

Figure::~Figure() { finish(); }

void Figure::finish() { pls_.reset(); }

int Figure::color_index(const Color& c) {
  for (size_t i = 0; i < colors_.size(); ++i) {
    const Color& e = colors_[i];
    if (e.r == c.r && e.g == c.g && e.b == c.b && e.alpha == c.alpha) {
      return static_cast<int>(i);
    }
  }
  if (colors_.size() >= 64) return 1;  // out of slots: black
  colors_.push_back(c);
  const int index = static_cast<int>(colors_.size()) - 1;
  pls_->scol0a(index, c.r, c.g, c.b, c.alpha);
  return index;
}

void Figure::set_color(const Color& c) { pls_->col0(color_index(c)); }

void Figure::set_title(const std::string& title, const std::string& subtitle) {
  if (!pls_) throw std::logic_error("Figure: drawing after finish()");
  has_title_ = true;
  pls_->vpor(0, 1, 0, 1);
  pls_->wind(0, 1, 0, 1);
  pls_->col0(1);
  pls_->schr(0, kText * 1.35);
  const double y =
      subtitle.empty() ? 1 - kTitleBand * 0.5 : 1 - kTitleBand * 0.38;
  pls_->ptex(0.5, y, 1, 0, 0.5, escape(title).c_str());
  if (!subtitle.empty()) {
    pls_->schr(0, kText * 0.95);
    pls_->ptex(0.5, 1 - kTitleBand * 0.82, 1, 0, 0.5, escape(subtitle).c_str());
  }
  pls_->schr(0, kText * 1.0);
}

void Figure::draw(int index, const Panel& panel) {
  if (!pls_) throw std::logic_error("Figure: drawing after finish()");
  const int row = index / cols_, col = index % cols_;
  const double top_all = 1 - kTitleBand;
  const double cell_h = top_all / rows_, cell_w = 1.0 / cols_;
  const bool outside = panel.legend == LegendPlace::kOutsideRight;
  const double x0 = col * cell_w + kLeft,
               x1 = (col + 1) * cell_w - (outside ? kLegendBand : kRight);
  const double cell_top = top_all - row * cell_h;
  const double y1 = cell_top - (panel.title.empty() ? 0.015 : kTop);
  const double y0 =
      cell_top - cell_h + (panel.show_x_labels ? kBottom : kBottomBare);

  // Data limits from every finite point and reference line.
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
  if (!std::isfinite(xl)) xl = 0, xh = 1;
  if (!std::isfinite(yl)) yl = 0, yh = 1;
  const auto [wx0, wx1] = panel.x_range ? *panel.x_range : padded(xl, xh, 0.0);
  const auto [wy0, wy1] = panel.y_range ? *panel.y_range : padded(yl, yh, 0.08);

  pls_->schr(0, kText * 0.9);
  pls_->vpor(x0, x1, y0, y1);
  pls_->wind(wx0, wx1, wy0, wy1);

  for (const Span& s : panel.spans) {
    const double a = std::max(s.x0, wx0), b = std::min(s.x1, wx1);
    if (!(b > a)) continue;
    const PLFLT px[4] = {a, b, b, a};
    const PLFLT py[4] = {wy0, wy0, wy1, wy1};
    set_color(s.color);
    pls_->fill(4, px, py);
  }
  // Light grid under the data.
  set_color({210, 210, 210, 1.0});
  pls_->width(0.5);
  pls_->box("g", 0, 0, "g", 0, 0);

  for (const RefLine& l : panel.lines) {
    set_color(l.color);
    pls_->lsty(l.line_style);
    pls_->width(1.2);
    if (l.vertical) {
      pls_->join(l.value, wy0, l.value, wy1);
    } else {
      pls_->join(wx0, l.value, wx1, l.value);
    }
  }
  for (const Series& s : panel.series) {
    set_color(s.color);
    pls_->width(s.width);
    pls_->lsty(s.line_style);
    const size_t n = std::min(s.x.size(), s.y.size());
    if (s.line) {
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
        if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
          rx.push_back(s.x[i]);
          ry.push_back(s.y[i]);
        } else {
          flush();
        }
      }
      flush();
    }
    if (s.markers) {
      std::vector<PLFLT> mx, my;
      for (size_t i = 0; i < n; ++i) {
        if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
          mx.push_back(s.x[i]);
          my.push_back(s.y[i]);
        }
      }
      pls_->schr(0, kText * 0.9 * s.marker_scale);
      if (!mx.empty()) {
        pls_->string(static_cast<PLINT>(mx.size()), mx.data(), my.data(),
                     s.marker.c_str());
      }
      pls_->schr(0, kText * 0.9);
    }
  }
  pls_->lsty(1);
  pls_->width(1.0);
  pls_->col0(1);
  pls_->box(panel.show_x_labels ? "bcnst" : "bcst", 0, 0, "bcnstv", 0, 0);
  if (panel.show_x_labels && !panel.x_label.empty()) {
    pls_->mtex("b", 2.6, 0.5, 0.5, escape(panel.x_label).c_str());
  }
  if (!panel.y_label.empty()) {
    pls_->mtex("l", 5.2, 0.5, 0.5, escape(panel.y_label).c_str());
  }
  if (!panel.title.empty()) {
    pls_->schr(0, kText * 1.0);
    pls_->mtex("t", 0.8, 0.0, 0.0, escape(panel.title).c_str());
    pls_->schr(0, kText * 0.9);
  }

  // Legend: series, then distinct span labels, then labelled lines.
  if (panel.legend == LegendPlace::kNone) return;
  std::vector<PLINT> opt, text_colors, box_colors, box_patterns, line_colors,
      line_styles, symbol_colors, symbol_numbers;
  std::vector<PLFLT> box_scales, box_widths, line_widths, symbol_scales;
  std::vector<std::string> texts, symbols;
  auto add = [&](PLINT o, const std::string& text, int color, int style,
                 double width, const std::string& symbol) {
    opt.push_back(o);
    texts.push_back(escape(text));
    text_colors.push_back(1);
    box_colors.push_back(color);
    box_patterns.push_back(0);
    box_scales.push_back(0.8);
    box_widths.push_back(1);
    line_colors.push_back(color);
    line_styles.push_back(style);
    line_widths.push_back(width);
    symbol_colors.push_back(color);
    symbol_scales.push_back(kText * 0.8);
    symbol_numbers.push_back(1);
    symbols.push_back(symbol);
  };
  for (const Series& s : panel.series) {
    if (s.label.empty()) continue;
    const PLINT o =
        (s.line ? PL_LEGEND_LINE : 0) | (s.markers ? PL_LEGEND_SYMBOL : 0);
    add(o, s.label, color_index(s.color), s.line_style, s.width, s.marker);
  }
  std::vector<std::string> span_labels;
  for (const Span& s : panel.spans) {
    if (s.label.empty() || std::find(span_labels.begin(), span_labels.end(),
                                     s.label) != span_labels.end()) {
      continue;
    }
    span_labels.push_back(s.label);
    add(PL_LEGEND_COLOR_BOX, s.label, color_index(s.color), 1, 1, "");
  }
  for (const RefLine& l : panel.lines) {
    if (l.label.empty()) continue;
    add(PL_LEGEND_LINE, l.label, color_index(l.color), l.line_style, 1.2, "");
  }
  if (opt.empty()) return;
  std::vector<const char*> text_ptrs, symbol_ptrs;
  for (const auto& t : texts) text_ptrs.push_back(t.c_str());
  for (const auto& s : symbols) symbol_ptrs.push_back(s.c_str());
  PLINT position = PL_POSITION_INSIDE;
  switch (panel.legend) {
    case LegendPlace::kTopRight:
      position |= PL_POSITION_TOP | PL_POSITION_RIGHT;
      break;
    case LegendPlace::kTopLeft:
      position |= PL_POSITION_TOP | PL_POSITION_LEFT;
      break;
    case LegendPlace::kOutsideRight:
      position = PL_POSITION_OUTSIDE | PL_POSITION_RIGHT;
      break;
    case LegendPlace::kBottomRight:
      position |= PL_POSITION_BOTTOM | PL_POSITION_RIGHT;
      break;
    default:
      position |= PL_POSITION_BOTTOM | PL_POSITION_LEFT;
      break;
  }
  PLFLT w = 0, h = 0;
  pls_->schr(0, kText * 0.85);
  pls_->legend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, position,
               outside ? 0.01 : 0.01, outside ? 0.0 : 0.02, 0.04, 0, 1, 1, 0, 0,
               static_cast<PLINT>(opt.size()), opt.data(), 1.0, kText * 0.85,
               2.0, 0.0, text_colors.data(), text_ptrs.data(),
               box_colors.data(), box_patterns.data(), box_scales.data(),
               box_widths.data(), line_colors.data(), line_styles.data(),
               line_widths.data(), symbol_colors.data(), symbol_scales.data(),
               symbol_numbers.data(), symbol_ptrs.data());
  pls_->schr(0, kText * 0.9);
}

}  // namespace pushlab
