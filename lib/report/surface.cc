#include "pushlab/report/surface.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pushlab {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
// A dense (n + 3)^2 solve and n kernels per lattice point: beyond this many
// points the tiles are shown.
constexpr size_t kMaxSplinePoints = 300;

struct P {
  double x, y;
};

double cross(const P& o, const P& a, const P& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Counter-clockwise convex hull (Andrew's monotone chain).
std::vector<P> convex_hull(std::vector<P> p) {
  std::sort(p.begin(), p.end(), [](const P& a, const P& b) {
    return a.x < b.x || (a.x == b.x && a.y < b.y);
  });
  std::vector<P> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k > 1 ? k - 1 : k);
  return h;
}

bool inside(const std::vector<P>& hull, const P& q) {
  for (size_t i = 0; i < hull.size(); ++i) {
    if (cross(hull[i], hull[(i + 1) % hull.size()], q) < -1e-9) return false;
  }
  return true;
}

double kernel(double r2) { return r2 > 0 ? 0.5 * r2 * std::log(r2) : 0.0; }

// Fritsch-Carlson slopes of a monotone piecewise cubic through (t, v).
std::vector<double> pchip_slopes(const std::vector<double>& t,
                                 const std::vector<double>& v) {
  const size_t n = t.size();
  std::vector<double> d(n, 0.0), m(n, 0.0);
  for (size_t i = 0; i + 1 < n; ++i)
    d[i] = (v[i + 1] - v[i]) / (t[i + 1] - t[i]);
  if (n == 2) return {d[0], d[0]};
  for (size_t i = 1; i + 1 < n; ++i) {
    if (d[i - 1] * d[i] <= 0) continue;  // a local extremum: flat there
    const double h0 = t[i] - t[i - 1], h1 = t[i + 1] - t[i];
    const double w0 = 2 * h1 + h0, w1 = h1 + 2 * h0;
    m[i] = (w0 + w1) / (w0 / d[i - 1] + w1 / d[i]);
  }
  // Ends: the one-sided three-point estimate, kept shape-preserving.
  auto end = [](double h0, double h1, double d0, double d1) {
    double e = ((2 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
    if (e * d0 <= 0) return 0.0;
    if (d0 * d1 <= 0 && std::fabs(e) > 3 * std::fabs(d0)) return 3 * d0;
    return e;
  };
  m[0] = end(t[1] - t[0], t[2] - t[1], d[0], d[1]);
  m[n - 1] = end(t[n - 1] - t[n - 2], t[n - 2] - t[n - 3], d[n - 2], d[n - 3]);
  return m;
}

double pchip_at(const std::vector<double>& t, const std::vector<double>& v,
                const std::vector<double>& m, double x) {
  size_t i = std::upper_bound(t.begin(), t.end(), x) - t.begin();
  i = std::clamp<size_t>(i, 1, t.size() - 1) - 1;
  const double h = t[i + 1] - t[i], s = std::clamp((x - t[i]) / h, 0.0, 1.0);
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * v[i] + (s3 - 2 * s2 + s) * h * m[i] +
         (-2 * s3 + 3 * s2) * v[i + 1] + (s3 - s2) * h * m[i + 1];
}

// Distinct sorted values.
std::vector<double> distinct(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

// The tensor-product monotone cubic over a complete rectilinear grid, or
// false when the points are not one (a cell missing, or a duplicate).
bool pchip_surface(const std::vector<double>& x, const std::vector<double>& y,
                   const std::vector<double>& value, const SurfaceLattice& l,
                   Surface& s) {
  const std::vector<double> xs = distinct(x), ys = distinct(y);
  if (xs.size() < 2 || ys.size() < 2 || xs.size() * ys.size() != x.size()) {
    return false;
  }
  std::vector<double> grid(xs.size() * ys.size(), kNan);
  for (size_t k = 0; k < x.size(); ++k) {
    const size_t i = std::lower_bound(xs.begin(), xs.end(), x[k]) - xs.begin();
    const size_t j = std::lower_bound(ys.begin(), ys.end(), y[k]) - ys.begin();
    if (!std::isnan(grid[i * ys.size() + j])) return false;
    grid[i * ys.size() + j] = value[k];
  }
  // Along x for every grid row, then along y for every lattice column.
  std::vector<std::vector<double>> rows(ys.size(), std::vector<double>(l.nx));
  for (size_t j = 0; j < ys.size(); ++j) {
    std::vector<double> v(xs.size());
    for (size_t i = 0; i < xs.size(); ++i) v[i] = grid[i * ys.size() + j];
    const std::vector<double> m = pchip_slopes(xs, v);
    for (int a = 0; a < l.nx; ++a) rows[j][a] = pchip_at(xs, v, m, l.x_at(a));
  }
  s.method = "monotone bicubic";
  s.z.assign(static_cast<size_t>(l.nx) * l.ny, kNan);
  for (int a = 0; a < l.nx; ++a) {
    const double xa = l.x_at(a);
    if (xa < xs.front() - 1e-9 || xa > xs.back() + 1e-9) continue;
    std::vector<double> v(ys.size());
    for (size_t j = 0; j < ys.size(); ++j) v[j] = rows[j][a];
    const std::vector<double> m = pchip_slopes(ys, v);
    for (int b = 0; b < l.ny; ++b) {
      const double yb = l.y_at(b);
      if (yb < ys.front() - 1e-9 || yb > ys.back() + 1e-9) continue;
      s.z[static_cast<size_t>(b) * l.nx + a] = pchip_at(ys, v, m, yb);
    }
  }
  return true;
}

// Calls f(q, z) for every lattice point: q in step units, z its value.
template <typename F>
Surface over_lattice(const SurfaceLattice& l, double sx, double sy,
                     const char* method, F f) {
  Surface s;
  s.method = method;
  s.z.assign(static_cast<size_t>(l.nx) * l.ny, kNan);
  for (int j = 0; j < l.ny; ++j) {
    for (int i = 0; i < l.nx; ++i) {
      f(P{l.x_at(i) / sx, l.y_at(j) / sy},
        s.z[static_cast<size_t>(j) * l.nx + i]);
    }
  }
  return s;
}

// Each point paints the lattice points within half a step of it (the
// nearest point wins): work in proportion to the points, not lattice x
// points.
Surface tiles(const std::vector<P>& p, const std::vector<double>& v,
              const SurfaceLattice& l, double sx, double sy) {
  Surface s;
  s.method = "nearest cell";
  s.z.assign(static_cast<size_t>(l.nx) * l.ny, kNan);
  std::vector<double> nearest(s.z.size(),
                              std::numeric_limits<double>::infinity());
  const double dx = l.nx > 1 ? (l.x1 - l.x0) / (l.nx - 1) : 1.0;
  const double dy = l.ny > 1 ? (l.y1 - l.y0) / (l.ny - 1) : 1.0;
  auto range = [](double lo, double hi, double origin, double step, int n) {
    const int a =
        std::max(0, static_cast<int>(std::ceil((lo - origin) / step - 1e-9)));
    const int b = std::min(
        n - 1, static_cast<int>(std::floor((hi - origin) / step + 1e-9)));
    return std::make_pair(a, b);
  };
  for (size_t k = 0; k < p.size(); ++k) {
    const auto [i0, i1] =
        range((p[k].x - 0.5) * sx, (p[k].x + 0.5) * sx, l.x0, dx, l.nx);
    const auto [j0, j1] =
        range((p[k].y - 0.5) * sy, (p[k].y + 0.5) * sy, l.y0, dy, l.ny);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const double d = std::max(std::fabs(l.x_at(i) / sx - p[k].x),
                                  std::fabs(l.y_at(j) / sy - p[k].y));
        const size_t at = static_cast<size_t>(j) * l.nx + i;
        if (d < nearest[at]) {
          nearest[at] = d;
          s.z[at] = v[k];
        }
      }
    }
  }
  return s;
}

}  // namespace

Surface interpolate_surface(const std::vector<double>& x,
                            const std::vector<double>& y,
                            const std::vector<double>& value,
                            const SurfaceLattice& l, double x_step,
                            double y_step) {
  if (x.size() != y.size() || x.size() != value.size()) {
    throw std::invalid_argument("interpolate_surface: sizes differ");
  }
  Surface grid;
  if (pchip_surface(x, y, value, l, grid)) return grid;
  const double sx = x_step > 0 ? x_step : 1.0, sy = y_step > 0 ? y_step : 1.0;
  std::vector<P> p;
  for (size_t k = 0; k < x.size(); ++k) p.push_back({x[k] / sx, y[k] / sy});
  const size_t n = p.size();
  const std::vector<P> hull = n >= 3 ? convex_hull(p) : std::vector<P>{};
  if (hull.size() < 3 || n > kMaxSplinePoints)
    return tiles(p, value, l, sx, sy);

  // [K P; P' 0] [w; a] = [v; 0], K_ij = phi(|p_i - p_j|), P_i = [1 x y].
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n + 3, n + 3);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n + 3);
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      const double dx = p[i].x - p[j].x, dy = p[i].y - p[j].y;
      a(i, j) = kernel(dx * dx + dy * dy);
    }
    a(i, n) = a(n, i) = 1;
    a(i, n + 1) = a(n + 1, i) = p[i].x;
    a(i, n + 2) = a(n + 2, i) = p[i].y;
    b(i) = value[i];
  }
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(a);
  if (lu.rank() < static_cast<Eigen::Index>(n + 3)) {
    return tiles(p, value, l, sx, sy);
  }
  const Eigen::VectorXd c = lu.solve(b);

  return over_lattice(
      l, sx, sy, "thin-plate spline", [&](const P& q, double& z) {
        if (!inside(hull, q)) return;
        double sum = c(n) + c(n + 1) * q.x + c(n + 2) * q.y;
        bool near = false;
        for (size_t k = 0; k < n; ++k) {
          const double dx = q.x - p[k].x, dy = q.y - p[k].y;
          near =
              near || (std::fabs(dx) <= 1 + 1e-9 && std::fabs(dy) <= 1 + 1e-9);
          sum += c(k) * kernel(dx * dx + dy * dy);
        }
        if (near) z = sum;
      });
}

std::vector<double> cell_edges(const std::vector<double>& centres,
                               double step) {
  std::vector<double> edges;
  if (centres.empty()) return edges;
  edges.push_back(centres.front() - step / 2);
  for (size_t i = 1; i < centres.size(); ++i)
    edges.push_back((centres[i - 1] + centres[i]) / 2);
  edges.push_back(centres.back() + step / 2);
  return edges;
}

void blank_boxes(Surface& surface, const SurfaceLattice& l,
                 const std::vector<CellBox>& boxes) {
  // A tolerance of a millionth of a lattice step: points on an edge are
  // blanked whatever the rounding of the lattice.
  const double tx = 1e-6 * (l.x1 - l.x0) / std::max(1, l.nx - 1);
  const double ty = 1e-6 * (l.y1 - l.y0) / std::max(1, l.ny - 1);
  for (const CellBox& b : boxes) {
    for (int j = 0; j < l.ny; ++j) {
      const double y = l.y_at(j);
      if (y < b.y0 - ty || y > b.y1 + ty) continue;
      for (int i = 0; i < l.nx; ++i) {
        const double x = l.x_at(i);
        if (x < b.x0 - tx || x > b.x1 + tx) continue;
        surface.z[static_cast<size_t>(j) * l.nx + i] = kNan;
      }
    }
  }
}

}  // namespace pushlab
