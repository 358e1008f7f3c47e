#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

class plstream;

namespace pushlab {

struct Color {
  int r = 0, g = 0, b = 0;
  double alpha = 1.0;
};

// A categorical palette (matplotlib's tab10), for series 0, 1, 2, ...
Color palette_color(int index);
Color with_alpha(Color color, double alpha);

// A continuous colour map: linear in RGB between evenly spaced stops.
struct ColorMap {
  std::vector<Color> stops;
  Color at(double t) const;  // t in [0, 1], clamped
};
ColorMap viridis();         // perceptually uniform, dark (low) to yellow (high)
ColorMap blue_white_red();  // diverging: -1 blue, 0 white, +1 red (for r)

// One line and/or set of markers (neither: a legend line of text only). A
// non-finite y breaks the line.
struct Series {
  std::vector<double> x, y;
  std::string label;  // empty: not in the legend
  Color color;
  bool line = true;
  bool markers = false;
  std::string marker = "●";   // a UTF-8 glyph
  double marker_scale = 1.0;  // 1: about the text height
  double width = 1.5;         // line width, pt
  int line_style = 1;         // PLplot pllsty: 1 solid, 2.. dashed
  // > 0: markers are filled discs of this radius in pixels instead of the
  // glyph, fast enough for thousands of points.
  double dot_px = 0;
  // Drawn behind each marker (glyph or dot), a little larger: an outline
  // that keeps the marker visible on any background (e.g. a heat map).
  std::optional<Color> marker_outline{};
};

// A line through (x, y); line_style as Series::line_style.
Series line_series(std::vector<double> x, std::vector<double> y,
                   std::string label, Color color, double width = 1.5,
                   int line_style = 1);
// Markers only: filled discs of `dot_px` pixels.
Series dot_series(std::vector<double> x, std::vector<double> y,
                  std::string label, Color color, double dot_px);

// A shaded x interval spanning the whole panel height (e.g. a push window).
struct Span {
  double x0 = 0, x1 = 0;
  Color color{128, 128, 128, 0.15};
  std::string label;  // one legend entry per distinct label
};

// A straight reference line across the panel.
struct RefLine {
  double value = 0;
  bool vertical = false;
  Color color{0, 0, 0, 0.6};
  int line_style = 2;
  std::string label;
};

// A field of values drawn as an image under everything else:
// z[iy * nx + ix] fills the cell (ix, iy) of an nx x ny lattice (both >= 2)
// whose outer edges span [x0, x1] x [y0, y1]; NaN cells stay blank.
struct Raster {
  int nx = 0, ny = 0;
  std::vector<double> z;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  ColorMap map = viridis();
  double z_min = 0, z_max = 1;  // the ends of the colour map
};

// A colour scale beside a panel (right of it), with its label and units.
struct ColorBar {
  std::string label;
  ColorMap map = viridis();
  double z_min = 0, z_max = 1;
};

// A filled and/or outlined polygon in world coordinates, drawn over the
// raster and under the series.
struct Polygon {
  std::vector<double> x, y;
  std::optional<Color> fill;
  std::optional<Color> edge;
  double width = 1.0;
  // > 0: PLplot's fill pattern (pat 1..8: lines at 0, 90, 45, -45, 30, -30
  // degrees, crossed 0/90, crossed 45/-45) in hatch_color over the fill,
  // e.g. for cells that have no value.
  int hatch = 0;
  Color hatch_color{90, 90, 90};
  std::string label;  // one legend entry (a box) per distinct label
};

// Text at a point in world coordinates, drawn over the series.
struct Label {
  double x = 0, y = 0;
  std::string text;
  Color color;
  double scale = 1.0;  // of the panel's text height
  double just = 0.5;   // 0 left, 0.5 centred, 1 right of (x, y)
};

enum class LegendPlace {
  kTopRight,
  kTopLeft,
  kBottomRight,
  kBottomLeft,
  kOutsideRight,  // right of the panel, which is narrowed to make room
  kBelow,         // under the panel's x label, in one row
  kNone
};

struct Panel {
  std::string title;
  std::string x_label, y_label;  // with units, e.g. "t (s)"
  std::vector<Series> series;
  std::vector<Span> spans;
  std::vector<RefLine> lines;
  std::optional<std::pair<double, double>> x_range, y_range;  // else data
  LegendPlace legend = LegendPlace::kTopRight;
  bool show_x_labels = true;      // off for panels stacked above a shared axis
  bool show_y_labels = true;      // off for panels beside a shared axis
  bool grid = true;               // light grid lines under the data
  double x_tick = 0, y_tick = 0;  // major tick spacing; 0: automatic
  std::optional<Raster> raster;
  std::optional<ColorBar> color_bar;
  std::vector<Polygon> polygons;
  std::vector<Label> labels;
  bool minor_ticks = true;
  // An outline around the panel's box (a highlight), over the axes.
  std::optional<Color> frame_color;
  double frame_width = 1.0;
};

// An arrow in a 3-D panel (world coordinates).
struct Arrow3 {
  std::array<double, 3> from{}, to{};
  Color color;
  double width = 1.0;
  int line_style = 1;
  double head = 0.15;  // head length as a fraction of the arrow's length
  std::string label;   // one legend entry per distinct label
  int layer = 0;       // higher layers are drawn over lower ones
};

// A 3-D box with arrows (e.g. rotation axes), seen from altitude/azimuth
// as PLplot's plw3d defines them.
struct Panel3D {
  std::string title;
  std::string x_label, y_label, z_label;  // with units
  std::array<std::pair<double, double>, 3> range{{{-1, 1}, {-1, 1}, {-1, 1}}};
  std::vector<Arrow3> arrows;  // by layer, each far to near
  double altitude_deg = 25, azimuth_deg = 35;
  std::optional<ColorBar> color_bar;
  LegendPlace legend = LegendPlace::kTopLeft;
};

// Where a panel goes on the page, as fractions of the page (0, 0 bottom
// left): the box itself, without its labels.
struct Viewport {
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
};

// A PNG figure (PLplot's cairo renderer) of rows x cols panels under one title,
// written when the Figure is destroyed or finish() is called. Not thread
// safe: PLplot keeps global state, so draw one figure at a time.
class Figure {
 public:
  Figure(const std::string& png_path, int width_px, int height_px, int rows = 1,
         int cols = 1);
  ~Figure();
  Figure(const Figure&) = delete;
  Figure& operator=(const Figure&) = delete;

  // The subtitle may hold one line break (two lines).
  void set_title(const std::string& title, const std::string& subtitle = "");
  // Draws `panel` in cell `index` (row-major).
  void draw(int index, const Panel& panel);
  // Draws `panel` with its box at `box`, for layouts other than the grid
  // (e.g. a scatter matrix). Its labels go outside the box.
  void draw_at(const Viewport& box, const Panel& panel);
  // Draws a 3-D panel in cell `index`.
  void draw3d(int index, const Panel3D& panel);
  // Text anywhere on the page (page fractions), rotated by angle_deg.
  void text(double x, double y, const std::string& text, double scale = 1.0,
            double angle_deg = 0, double just = 0.5, Color color = {});
  // One colour bar for every panel of the page, in a band right of the grid
  // of cells (which narrows to make room): call it before drawing the
  // panels, which then carry no colour bar of their own.
  void set_shared_color_bar(const ColorBar& bar);
  // Scales all text drawn from now on (1: the default, sized for a page of
  // about 1200 px; large pages of small panels want less).
  void set_text_scale(double scale);
  // Closes the file; further drawing is an error.
  void finish();

 private:
  int color_index(const Color& color);
  void set_color(const Color& color);
  // Any colour, without using up a legend slot (for many distinct colours).
  void set_rgb(const Color& color);
  // legend_rows: rows of a legend below the panel (0: none there).
  Viewport cell_box(int index, bool title, bool x_labels, bool legend_right,
                    int legend_rows, bool color_bar) const;
  double band_scale() const;
  void draw_raster(const Raster& r);
  // The steps of draw_at, in drawing order; `window` is the panel's world
  // window {x0, x1, y0, y1}.
  void draw_underlay(const Panel& panel, const std::array<double, 4>& window);
  void draw_ref_lines(const std::vector<RefLine>& lines,
                      const std::array<double, 4>& window);
  void draw_series(const Series& series, const Viewport& box,
                   const std::array<double, 4>& window);
  // One line per run of finite points.
  void draw_polyline(const std::vector<double>& x,
                     const std::vector<double>& y);
  void draw_glyph_markers(const Series& series);
  // The box with its ticks, the optional frame and the axis labels.
  void draw_axes(const Panel& panel, const std::array<double, 4>& window);
  void draw_color_bar(const Viewport& box, const ColorBar& bar);

  void draw_dots(const std::vector<double>& x, const std::vector<double>& y,
                 double radius_px, const Color& color, const Viewport& box,
                 double wx0, double wx1, double wy0, double wy1);
  // One legend line: PL_LEGEND_* options, text, colour, line, symbol.
  struct LegendEntry {
    int options = 0;
    std::string text;
    Color color;
    int line_style = 1;
    double width = 1;
    std::string symbol;
    int pattern = 0;  // a colour box's fill pattern (Polygon::hatch)
  };
  std::vector<LegendEntry> legend_entries(const Panel& panel) const;
  void draw_legend(const std::vector<LegendEntry>& entries, LegendPlace place);
  // A panel's title, colour bar and legend, after its contents; `window` is
  // the panel's world window, restored for the legend.
  void draw_panel_extras(const Viewport& box,
                         const std::array<double, 4>& window,
                         const std::string& title,
                         const std::optional<ColorBar>& color_bar,
                         const std::vector<LegendEntry>& legend,
                         LegendPlace place);

  std::unique_ptr<plstream> pls_;
  std::string png_path_;
  std::vector<unsigned char> pixels_;  // RGB, drawn into by PLplot's memcairo
  int width_px_, height_px_;
  int rows_, cols_;
  bool has_title_ = false;
  double text_;                 // character height factor (plschr)
  double shared_bar_band_ = 0;  // page width taken by set_shared_color_bar
  std::vector<Color> colors_;   // cmap0 entries in use (index = position)
};

}  // namespace pushlab
