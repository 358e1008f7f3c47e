#pragma once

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
Color with_alpha(Color c, double alpha);

// One line and/or set of markers. A non-finite y breaks the line.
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
};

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

enum class LegendPlace {
  kTopRight,
  kTopLeft,
  kBottomRight,
  kBottomLeft,
  kOutsideRight,  // right of the panel, which is narrowed to make room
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
  bool show_x_labels = true;  // off for panels stacked above a shared axis
};

// A PNG figure (PLplot, pngcairo) of rows x cols panels under one title,
// written when the Figure is destroyed or finish() is called. Not thread
// safe: PLplot keeps global state, so draw one figure at a time.
class Figure {
 public:
  Figure(const std::string& png_path, int width_px, int height_px, int rows = 1,
         int cols = 1);
  ~Figure();
  Figure(const Figure&) = delete;
  Figure& operator=(const Figure&) = delete;

  void set_title(const std::string& title, const std::string& subtitle = "");
  // Draws `panel` in cell `index` (row-major).
  void draw(int index, const Panel& panel);
  // Closes the file; further drawing is an error.
  void finish();

 private:
  int color_index(const Color& c);
  void set_color(const Color& c);

  std::unique_ptr<plstream> pls_;
  int rows_, cols_;
  bool has_title_ = false;
  std::vector<Color> colors_;  // cmap0 entries in use (index = position)
};

}  // namespace pushlab
