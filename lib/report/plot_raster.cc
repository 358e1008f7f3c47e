// Figure's fields of colour: rasters (heat maps, densities), colour bars,
// and discs for many points.

#include <plplot/plstream.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "pushlab/report/plot.h"
#include "pushlab/report/plot_style.h"

namespace pushlab {

using plot_detail::escape;

void Figure::draw_raster(const Raster& r) {
  if (r.nx < 2 || r.ny < 2 || r.z.size() != static_cast<size_t>(r.nx) * r.ny) {
    throw std::invalid_argument(
        "Raster: needs nx, ny >= 2 and z of nx * ny values");
  }
  std::vector<PLFLT> intensity, red, green, blue, alpha;
  for (size_t i = 0; i < r.map.stops.size(); ++i) {
    const Color& c = r.map.stops[i];
    intensity.push_back(r.map.stops.size() > 1
                            ? static_cast<double>(i) / (r.map.stops.size() - 1)
                            : 0.0);
    red.push_back(c.r / 255.0);
    green.push_back(c.g / 255.0);
    blue.push_back(c.b / 255.0);
    alpha.push_back(c.alpha);
  }
  pls_->scmap1n(256);
  pls_->scmap1la(true, static_cast<PLINT>(intensity.size()), intensity.data(),
                 red.data(), green.data(), blue.data(), alpha.data());
  // plimagefr wants data[ix][iy] and skips values outside [lo, hi]: blank
  // cells get a value far below the range.
  constexpr double kBlank = -1e300;
  std::vector<std::vector<PLFLT>> columns(r.nx, std::vector<PLFLT>(r.ny));
  std::vector<const PLFLT*> pointers(r.nx);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int ix = 0; ix < r.nx; ++ix) {
    for (int iy = 0; iy < r.ny; ++iy) {
      const double v = r.z[static_cast<size_t>(iy) * r.nx + ix];
      columns[ix][iy] = std::isfinite(v) ? v : kBlank;
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    }
    pointers[ix] = columns[ix].data();
  }
  if (!std::isfinite(lo)) return;  // nothing to draw
  // plimagefr draws everything, blanks included, when lo == hi.
  const double margin = std::max(std::fabs(lo), 1.0) * 1e-9;
  lo -= margin;
  hi += margin;
  const double z0 = r.z_max > r.z_min ? r.z_min : r.z_min - 1;
  const double z1 = r.z_max > r.z_min ? r.z_max : r.z_min + 1;
  // PLplot 5.15's image path places data[i][j] on the cell whose lower-left
  // corner is xmin + i (xmax - xmin) / (nx - 1), not nx: pass the corner of
  // the last cell so that the raster spans exactly [x0, x1] x [y0, y1].
  const double w = (r.x1 - r.x0) / r.nx, h = (r.y1 - r.y0) / r.ny;
  pls_->imagefr(pointers.data(), r.nx, r.ny, r.x0, r.x1 - w, r.y0, r.y1 - h, lo,
                hi, z0, z1, nullptr, nullptr);
}

double Figure::band_scale() const {
  // Text is sized by the page's height: on a page of several columns the
  // bands for labels are narrower fractions of its width (1 for one column,
  // as the layout constants were chosen for a page of about 1150 x 900,
  // with some room more for the labels between columns).
  if (cols_ == 1) return 1.0;
  return std::min(1.0,
                  1.6 * height_px_ / width_px_ * text_ / plot_detail::kText);
}

void Figure::draw_color_bar(const Viewport& box, const ColorBar& bar) {
  const double h = band_scale();
  const double x0 = box.x1 + 0.018 * h, x1 = x0 + 0.022 * h;
  pls_->vpor(x0, x1, box.y0, box.y1);
  const double z0 = bar.z_max > bar.z_min ? bar.z_min : bar.z_min - 1;
  const double z1 = bar.z_max > bar.z_min ? bar.z_max : bar.z_min + 1;
  pls_->wind(0, 1, z0, z1);
  Raster r;
  r.nx = 2;
  r.ny = 256;
  r.x0 = 0;
  r.x1 = 1;
  r.y0 = z0;
  r.y1 = z1;
  r.map = bar.map;
  r.z_min = z0;
  r.z_max = z1;
  for (int j = 0; j < r.ny; ++j) {
    for (int i = 0; i < r.nx; ++i) {
      r.z.push_back(z0 + (z1 - z0) * (j + 0.5) / r.ny);
    }
  }
  draw_raster(r);
  pls_->col0(1);
  pls_->width(1.0);
  pls_->schr(0, text_ * 0.85);
  // Fixed-point labels with just enough decimals, rather than PLplot's
  // detached "(x10^-2)" for small values.
  const int digits =
      std::max(0, static_cast<int>(-std::floor(std::log10((z1 - z0) / 4))));
  pls_->prec(1, digits);
  pls_->box("bc", 0, 0, "bcmstvf", 0, 0);
  pls_->prec(0, 0);
  pls_->mtex("r", 5.4, 0.5, 0.5, escape(bar.label).c_str());
  pls_->schr(0, text_ * 0.9);
}

void Figure::draw_dots(const std::vector<double>& x,
                       const std::vector<double>& y, double radius_px,
                       const Color& color, const Viewport& box, double wx0,
                       double wx1, double wy0, double wy1) {
  // A disc of radius_px pixels in world units along each axis.
  const double rx = radius_px * (wx1 - wx0) / ((box.x1 - box.x0) * width_px_);
  const double ry = radius_px * (wy1 - wy0) / ((box.y1 - box.y0) * height_px_);
  constexpr int kSides = 12;
  PLFLT cx[kSides], cy[kSides], px[kSides], py[kSides];
  for (int k = 0; k < kSides; ++k) {
    cx[k] = rx * std::cos(2 * M_PI * k / kSides);
    cy[k] = ry * std::sin(2 * M_PI * k / kSides);
  }
  set_rgb(color);
  const size_t n = std::min(x.size(), y.size());
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
    for (int k = 0; k < kSides; ++k) {
      px[k] = x[i] + cx[k];
      py[k] = y[i] + cy[k];
    }
    pls_->fill(kSides, px, py);
  }
}

}  // namespace pushlab
