// Figure::draw3d: arrows in a 3-D box (PLplot's plw3d parallel projection).

#include <plplot/plstream.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "pushlab/report/plot.h"
#include "pushlab/report/plot_style.h"
#include "pushlab/stats/angles.h"

namespace pushlab {
namespace {

using plot_detail::escape;

// The box's size in plw3d's normalised units (x, y, z).
constexpr double kBase[3] = {1.0, 1.0, 0.9};

using V3 = std::array<double, 3>;

V3 sub(const V3& a, const V3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
double dot(const V3& a, const V3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
V3 cross(const V3& a, const V3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
          a[0] * b[1] - a[1] * b[0]};
}
double norm(const V3& a) { return std::sqrt(dot(a, a)); }

}  // namespace

void Figure::draw3d(int index, const Panel3D& panel) {
  if (!pls_) throw std::logic_error("Figure: drawing after finish()");
  std::vector<LegendEntry> entries;
  std::vector<std::string> seen;
  for (const Arrow3& a : panel.arrows) {
    if (a.label.empty() ||
        std::find(seen.begin(), seen.end(), a.label) != seen.end()) {
      continue;
    }
    seen.push_back(a.label);
    entries.push_back(
        {PL_LEGEND_LINE, a.label, a.color, a.line_style, a.width, ""});
  }
  const Viewport box = cell_box(index, !panel.title.empty(), true,
                                panel.legend == LegendPlace::kOutsideRight,
                                panel.legend == LegendPlace::kBelow
                                    ? static_cast<int>(entries.size())
                                    : 0,
                                panel.color_bar.has_value());
  pls_->vpor(box.x0, box.x1, box.y0, box.y1);
  // The 2-D window the projected box is drawn into.
  constexpr std::array<double, 4> kWindow{-0.95, 0.95, -0.75, 1.35};
  pls_->wind(kWindow[0], kWindow[1], kWindow[2], kWindow[3]);
  const auto& r = panel.range;
  pls_->w3d(kBase[0], kBase[1], kBase[2], r[0].first, r[0].second, r[1].first,
            r[1].second, r[2].first, r[2].second, panel.altitude_deg,
            panel.azimuth_deg);
  pls_->schr(0, text_ * 0.85);
  pls_->col0(1);
  pls_->width(1.0);
  pls_->box3("bnstu", escape(panel.x_label).c_str(), 0, 0, "bnstu",
             escape(panel.y_label).c_str(), 0, 0, "bcdmnstuv",
             escape(panel.z_label).c_str(), 0, 0);

  // In normalised box units, where plw3d's projection is a rotation: the
  // direction towards the viewer (from its cxx..cyz coefficients) and each
  // axis' scale.
  const double az = panel.azimuth_deg * kRadPerDeg,
               alt = panel.altitude_deg * kRadPerDeg;
  const V3 viewer{-std::sin(az) * std::cos(alt), -std::cos(az) * std::cos(alt),
                  std::sin(alt)};
  V3 scale;
  for (int k = 0; k < 3; ++k) {
    const double span = r[k].second - r[k].first;
    scale[k] = span > 0 ? kBase[k] / span : 1.0;
  }
  auto normalised = [&](const V3& p) {
    return V3{p[0] * scale[0], p[1] * scale[1], p[2] * scale[2]};
  };
  auto world = [&](const V3& p) {
    return V3{p[0] / scale[0], p[1] / scale[1], p[2] / scale[2]};
  };

  // By layer, then far to near, so that nearer arrows are drawn over
  // farther ones.
  std::vector<size_t> order(panel.arrows.size());
  std::iota(order.begin(), order.end(), 0);
  std::vector<double> depth(panel.arrows.size());
  for (size_t i = 0; i < panel.arrows.size(); ++i) {
    const Arrow3& a = panel.arrows[i];
    const V3 mid{(a.from[0] + a.to[0]) / 2, (a.from[1] + a.to[1]) / 2,
                 (a.from[2] + a.to[2]) / 2};
    depth[i] = dot(normalised(mid), viewer);
  }
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    const int la = panel.arrows[a].layer, lb = panel.arrows[b].layer;
    return la != lb ? la < lb : depth[a] < depth[b];
  });
  for (size_t i : order) {
    const Arrow3& a = panel.arrows[i];
    set_rgb(a.color);
    pls_->width(a.width);
    pls_->lsty(a.line_style);
    // The shaft and, when it has one, the head in one polyline (from, tip,
    // wing, tip, wing): one call instead of three for thousands of arrows.
    std::vector<PLFLT> x{a.from[0], a.to[0]}, y{a.from[1], a.to[1]},
        z{a.from[2], a.to[2]};
    // The head's wings lie in the screen plane: perpendicular to both the
    // arrow and the viewing direction, so they always show at full size.
    const V3 d = sub(normalised(a.to), normalised(a.from));
    const double length = norm(d);
    const V3 u = length > 0 ? V3{d[0] / length, d[1] / length, d[2] / length}
                            : V3{0, 0, 0};
    const V3 side = cross(u, viewer);
    const double side_length = norm(side);
    // No head for a zero arrow or one pointing at the viewer.
    if (a.head > 0 && side_length > 1e-9) {
      const double h = a.head * length;
      const V3 tip = normalised(a.to);
      for (double sign : {-1.0, 1.0}) {
        const double k = sign * 0.45 * h / side_length;
        const V3 w = world({tip[0] - h * u[0] + k * side[0],
                            tip[1] - h * u[1] + k * side[1],
                            tip[2] - h * u[2] + k * side[2]});
        if (sign > 0) {
          x.push_back(a.to[0]);
          y.push_back(a.to[1]);
          z.push_back(a.to[2]);
        }
        x.push_back(w[0]);
        y.push_back(w[1]);
        z.push_back(w[2]);
      }
    }
    pls_->line3(static_cast<PLINT>(x.size()), x.data(), y.data(), z.data());
    pls_->lsty(1);
  }
  draw_panel_extras(box, kWindow, panel.title, panel.color_bar, entries,
                    panel.legend);
}

}  // namespace pushlab
