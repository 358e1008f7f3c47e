// The figures of `pushlab simulate train` (Figs. 5.4-5.10) and rbfn_mse.csv.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "pushlab/io/csv_writer.h"
#include "pushlab/learn/push_environment.h"
#include "pushlab/report/plot.h"
#include "pushlab/stats/angles.h"
#include "simulate.h"

namespace pushlab {
namespace {

const Color kData{214, 39, 40};    // training pushes (the thesis's red dots)
const Color kStars{31, 119, 180};  // Fig. 5.7's blue stars
const Color kNet{214, 39, 40};     // the network (red line)
const Color kHalo{255, 255, 255};

std::string output_label(int n) {
  switch (n) {
    case kVisualNet:
      return "R_V [rad]";
    case kPk1Net:
      return "pk1 [counts/s]";
    case kPk2Net:
      return "pk2 [counts/s]";
    default:
      return "pk4 [counts]";
  }
}

}  // namespace

std::string rbfn_mse_csv(const SimulatorTraining& t) {
  CsvWriter w({"network", "units", "kernels", "sigma", "n", "mse", "n_fit",
               "mse_fit", "n_heldout", "mse_heldout"});
  for (int n = 0; n < kSimulatorNetworks; ++n) {
    const NetworkReport& r = t.reports[n];
    const bool held = r.n_heldout > 0;
    w.cell(std::string(network_name(n)))
        .cell(std::string(network_units(n)))
        .cell(r.kernels)
        .cell(t.simulator.networks[n].sigma)
        .cell(static_cast<long long>(r.n))
        .cell(r.mse)
        .cell(static_cast<long long>(r.n_fit))
        .cell(held ? std::optional<double>(r.mse_fit) : std::nullopt)
        .cell(static_cast<long long>(r.n_heldout))
        .cell(held ? std::optional<double>(r.mse_heldout) : std::nullopt);
    w.end_row();
  }
  return w.text();
}

void plot_network_slices(const std::string& png_path,
                         const SimulatorTraining& t, int network,
                         const std::string& session) {
  const Simulator& sim = t.simulator;
  const NetworkData& data = t.data[network];
  const std::vector<double> slices{0, 1, 2, 4, 6, 8, 10, 12};
  constexpr double kLo = -75, kHi = 75;
  constexpr int kN = 61;
  const double step = (kHi - kLo) / (kN - 1);
  std::vector<std::vector<double>> z(slices.size());
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (size_t s = 0; s < slices.size(); ++s) {
    z[s].resize(kN * kN);
    for (int ia = 0; ia < kN; ++ia) {
      for (int it = 0; it < kN; ++it) {
        const double v = sim.evaluate(
            network,
            sim.standardise(kLo + it * step, kLo + ia * step, slices[s]));
        z[s][ia * kN + it] = v;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
  }
  for (Eigen::Index i = 0; i < data.targets.size(); ++i) {
    lo = std::min(lo, data.targets[i]);
    hi = std::max(hi, data.targets[i]);
  }
  if (!(hi > lo)) hi = lo + 1;

  Figure fig(png_path, 2200, 1000, 2, 4);
  fig.set_title(
      fmt::format("{} network over the push direction at fixed push "
                  "distances (Fig. 5.{})",
                  network_name(network), network == kVisualNet ? 4 : 9),
      fmt::format("{}: {} kernels, σ = {:g} on standardised inputs, MSE {:.3g} "
                  "({})²; red dots: the training pushes at that distance",
                  session, sim.networks[network].kernels(),
                  sim.networks[network].sigma, t.reports[network].mse,
                  network_units(network)));
  fig.set_text_scale(0.85);
  for (size_t s = 0; s < slices.size(); ++s) {
    Panel p;
    p.title = fmt::format("push distance {:g} mm", slices[s]);
    p.x_label = "θ [deg]";
    p.y_label = "α [deg]";
    p.x_range = std::make_pair(kLo, kHi);
    p.y_range = std::make_pair(kLo, kHi);
    p.x_tick = 30;
    p.y_tick = 30;
    p.grid = false;
    Raster r;
    r.nx = r.ny = kN;
    r.x0 = r.y0 = kLo - step / 2;
    r.x1 = r.y1 = kHi + step / 2;
    r.z = z[s];
    r.z_min = lo;
    r.z_max = hi;
    p.raster = r;
    p.color_bar = ColorBar{output_label(network), r.map, lo, hi};
    Series pts;
    pts.line = false;
    pts.markers = true;
    pts.dot_px = 3;
    pts.color = kData;
    pts.marker_outline = kHalo;
    for (Eigen::Index i = 0; i < data.inputs.rows(); ++i) {
      if (std::fabs(data.inputs(i, 2) - slices[s]) > 1e-9) continue;
      pts.x.push_back(data.inputs(i, 0));
      pts.y.push_back(data.inputs(i, 1));
    }
    if (!pts.x.empty()) p.series.push_back(pts);
    p.legend = LegendPlace::kNone;
    fig.draw(static_cast<int>(s), p);
  }
  fig.finish();  // throws OutputError where the destructor would not
}

void plot_visual_cartesian(const std::string& png_path,
                           const SimulatorTraining& t,
                           const std::string& session) {
  const Simulator& sim = t.simulator;
  constexpr double kSlice = 6;  // Fig. 5.5 shows the 6 mm slice
  std::vector<double> angles;
  for (double a = -60; a <= 60 + 1e-9; a += 15) angles.push_back(a);

  // Colour scale over both panels.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double d = 1; d <= 10; ++d)
    for (double th : angles)
      for (double al : angles) {
        const double v = sim.evaluate(kVisualNet, sim.standardise(th, al, d));
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
  if (!(hi > lo)) hi = lo + 1;
  const ColorMap map = viridis();
  auto colour = [&](double v) { return map.at((v - lo) / (hi - lo)); };

  Figure fig(png_path, 1700, 800, 1, 2);
  fig.set_title(
      "Visual network in the push space (Figs. 5.5, 5.6)",
      fmt::format("{}: push frame x1 along the nominal push; colour R_V",
                  session));

  Panel3D a;
  a.title = fmt::format(
      "push distance {:g} mm: arrow = direction (θ, α), length R_V x 100 "
      "mm/rad",
      kSlice);
  a.x_label = "x1 [mm]";
  a.y_label = "x2 [mm]";
  a.z_label = "x3 [mm]";
  double reach = 0;
  for (double th : angles)
    for (double al : angles) {
      const double v =
          sim.evaluate(kVisualNet, sim.standardise(th, al, kSlice));
      const Eigen::Vector3d d = PushEnvironment::direction(
          Eigen::Vector2d(th * kRadPerDeg, al * kRadPerDeg));
      const Eigen::Vector3d tip = 100 * std::max(v, 0.0) * d;
      reach = std::max(reach, tip.cwiseAbs().maxCoeff());
      Arrow3 arrow;
      arrow.to = {tip[0], tip[1], tip[2]};
      arrow.color = colour(v);
      arrow.head = 0.12;
      a.arrows.push_back(arrow);
    }
  reach = std::max(reach, 1.0) * 1.1;
  a.range = {{{0, reach}, {-reach, reach}, {-reach, reach}}};
  a.color_bar = ColorBar{"R_V [rad]", map, lo, hi};
  a.legend = LegendPlace::kNone;
  fig.draw3d(0, a);

  Panel3D b;
  b.title = "1..10 mm: segment (d-1 .. d) mm along (θ, α), coloured by R_V";
  b.x_label = "x1 [mm]";
  b.y_label = "x2 [mm]";
  b.z_label = "x3 [mm]";
  for (double d = 1; d <= 10; ++d)
    for (double th : angles)
      for (double al : angles) {
        const double v = sim.evaluate(kVisualNet, sim.standardise(th, al, d));
        const Eigen::Vector3d u = PushEnvironment::direction(
            Eigen::Vector2d(th * kRadPerDeg, al * kRadPerDeg));
        Arrow3 arrow;
        const Eigen::Vector3d from = (d - 1) * u, to = d * u;
        arrow.from = {from[0], from[1], from[2]};
        arrow.to = {to[0], to[1], to[2]};
        arrow.color = colour(v);
        arrow.head = 0;
        arrow.width = 2;
        b.arrows.push_back(arrow);
      }
  b.range = {{{0, 10}, {-9, 9}, {-9, 9}}};
  b.color_bar = ColorBar{"R_V [rad]", map, lo, hi};
  b.legend = LegendPlace::kNone;
  fig.draw3d(1, b);
  fig.finish();  // throws OutputError where the destructor would not
}

void plot_network_sequence(const std::string& png_path,
                           const SimulatorTraining& t,
                           const std::string& session) {
  const Simulator& sim = t.simulator;
  Figure fig(png_path, 1600, 1300, 4, 1);
  fig.set_title(
      "Networks against the training pushes in the order of "
      "Algorithm 1 (Figs. 5.7, 5.8, 5.10(a))",
      fmt::format("{}: push distance 2..10 mm, then θ, then α; stars: "
                  "measured, line: RBFN",
                  session));
  for (int n = 0; n < kSimulatorNetworks; ++n) {
    const NetworkData& d = t.data[n];
    Panel p;
    p.title = fmt::format("{} network: {} kernels, MSE {:.3g} ({})²",
                          network_name(n), sim.networks[n].kernels(),
                          t.reports[n].mse, network_units(n));
    p.x_label = "push index in Algorithm 1 order";
    p.y_label = output_label(n);
    p.show_x_labels = n == kSimulatorNetworks - 1;
    Series measured, fitted;
    measured.line = false;
    measured.markers = true;
    measured.marker = "*";
    measured.marker_scale = 0.7;
    measured.color = kStars;
    measured.label = "training pushes";
    fitted.color = kNet;
    fitted.width = 1.2;
    fitted.label = "RBFN";
    for (Eigen::Index i = 0; i < d.inputs.rows(); ++i) {
      measured.x.push_back(static_cast<double>(i));
      measured.y.push_back(d.targets[i]);
      fitted.x.push_back(static_cast<double>(i));
      fitted.y.push_back(sim.evaluate(
          n, sim.standardise(d.inputs(i, 0), d.inputs(i, 1), d.inputs(i, 2))));
    }
    p.series = {measured, fitted};
    p.legend = LegendPlace::kTopLeft;
    fig.draw(n, p);
  }
  fig.finish();  // throws OutputError where the destructor would not
}

void plot_pk4_distribution(const std::string& png_path,
                           const SimulatorTraining& t,
                           const std::string& session) {
  const Eigen::VectorXd& v = t.data[kPk4Net].targets;
  const double mean = t.simulator.pk4_mean, sd = t.simulator.pk4_sd;
  const double lo = v.minCoeff(), hi = v.maxCoeff();
  const int bins = std::clamp(static_cast<int>(std::sqrt(v.size())), 5, 40);
  const double width = hi > lo ? (hi - lo) / bins : 1.0;
  std::vector<double> count(bins, 0.0);
  for (Eigen::Index i = 0; i < v.size(); ++i)
    ++count[std::min(bins - 1, static_cast<int>((v[i] - lo) / width))];
  Series hist, gauss;
  hist.label = fmt::format("measured pk4 ({} pushes, {} bins)", v.size(), bins);
  hist.color = kNet;
  hist.width = 2;
  for (int b = 0; b < bins; ++b) {
    hist.x.push_back(lo + (b + 0.5) * width);
    hist.y.push_back(count[b] / (static_cast<double>(v.size()) * width));
  }
  gauss.label = fmt::format("fitted Gaussian N({:.3g}, {:.3g}²)", mean, sd);
  gauss.color = kStars;
  gauss.line_style = 2;
  gauss.width = 2;
  const double g0 = std::min(lo, mean - 3 * sd),
               g1 = std::max(hi, mean + 3 * sd);
  for (int i = 0; i <= 200; ++i) {
    const double x = g0 + (g1 - g0) * i / 200.0;
    gauss.x.push_back(x);
    gauss.y.push_back(sd > 0 ? std::exp(-0.5 * std::pow((x - mean) / sd, 2)) /
                                   (sd * std::sqrt(2 * std::numbers::pi))
                             : 0.0);
  }
  Figure fig(png_path, 1100, 750);
  fig.set_title("pk4 distribution and its Gaussian (Fig. 5.10(b))", session);
  Panel p;
  p.x_label = "pk4 [counts]";
  p.y_label = "density [1/counts]";
  p.series = {hist, gauss};
  p.legend = LegendPlace::kTopRight;
  fig.draw(0, p);
  fig.finish();  // throws OutputError where the destructor would not
}

}  // namespace pushlab
