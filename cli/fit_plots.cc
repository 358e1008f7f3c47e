// The figures of `pushlab fit`: each law's data with its fit, 95 %
// confidence band and residual panel (as Figs. 4.16, 4.17, 4.30, 4.32-4.34).

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "fit.h"
#include "pushlab/models/direction_fit.h"
#include "pushlab/models/linear_law.h"
#include "pushlab/report/plot.h"

namespace pushlab {
namespace {

const Color kData{31, 119, 180};
const Color kPush{150, 150, 150};
const Color kFit{214, 39, 40};
const Color kBand{214, 39, 40, 0.18};
const Color kModel{44, 160, 44};

// tab10 without blue (the means) and red (the fit): orange, green, purple...
Color sequence_color(size_t rank) {
  const int index = static_cast<int>(rank);  // 1-based
  return palette_color(index >= 3 ? index + 1 : index);
}

std::string law_name(const FitResult& result) {
  if (result.law == "distance") return "distance law";
  if (result.law == "direction") return "direction law";
  if (result.law == "stiffness") return "stiffness law";
  if (result.law == "force_balance") return "force balance";
  return "haptic map Tr_H";
}

constexpr int kSteps = 200;  // points of each drawn curve

// The x range: the data's, with the pushes behind a fit over means, and 5 %
// padding.
std::pair<double, double> x_range(const std::vector<double>& xs,
                                  const std::vector<double>& push_x) {
  double lo = *std::min_element(xs.begin(), xs.end());
  double hi = *std::max_element(xs.begin(), xs.end());
  for (double v : push_x) lo = std::min(lo, v), hi = std::max(hi, v);
  const double pad = 0.05 * (hi - lo > 0 ? hi - lo : 1.0);
  lo -= pad;
  hi += pad;
  return {lo, hi};
}

// The single pushes behind a fit over means: grey, or each manipulation
// sequence's pushes in its own colour (the thesis keeps them apart).
void add_push_series(const FitResult& result, Panel& top) {
  if (!result.push_x.empty() && result.push_sequence.empty()) {
    top.series.push_back(dot_series(
        result.push_x, result.push_y,
        fmt::format("single pushes ({})", result.push_x.size()), kPush, 2.5));
  }
  std::vector<std::string> seen;
  for (const std::string& seq : result.push_sequence) {
    if (std::find(seen.begin(), seen.end(), seq) != seen.end()) continue;
    seen.push_back(seq);
    std::vector<double> sx, sy;
    for (size_t i = 0; i < result.push_x.size(); ++i) {
      if (result.push_sequence[i] != seq) continue;
      sx.push_back(result.push_x[i]);
      sy.push_back(result.push_y[i]);
    }
    // Joined in push order, so that each sequence reads as one curve.
    Series pushes = dot_series(sx, sy,
                               fmt::format("sequence {} pushes ({})",
                                           seq.empty() ? "-" : seq, sx.size()),
                               sequence_color(seen.size()), 3);
    pushes.line = true;
    pushes.width = 0.8;
    top.series.push_back(pushes);
  }
}

// The fitted mean and its 95 % band over [lo, hi] (for the haptic map the
// identity, without a band).
struct FitCurve {
  std::vector<double> x, mean, band_lo, band_hi;
};

FitCurve fit_curve(const FitResult& result, double lo, double hi) {
  const bool map = result.law == "haptic_map";
  FitCurve curve;
  for (int i = 0; i <= kSteps; ++i) {
    const double x = lo + (hi - lo) * i / kSteps;
    double mean = x, half = 0;
    if (result.law == "direction") {
      mean = direction_law(result.fit, x);
      half = direction_band(result.fit, x);
    } else if (!map) {
      const BandPoint b = line_band(result.fit, x);
      mean = b.mean;
      half = b.half_width;
    }
    curve.x.push_back(x);
    curve.mean.push_back(mean);
    curve.band_lo.push_back(mean - half);
    curve.band_hi.push_back(mean + half);
  }
  return curve;
}

void add_band(const FitCurve& curve, Panel& top) {
  Polygon band;
  band.x = curve.x;
  band.y = curve.band_lo;
  band.x.insert(band.x.end(), curve.x.rbegin(), curve.x.rend());
  band.y.insert(band.y.end(), curve.band_hi.rbegin(), curve.band_hi.rend());
  band.fill = kBand;
  top.polygons.push_back(band);
  top.series.push_back(line_series(curve.x, curve.band_lo,
                                   "95 % confidence band of the fit",
                                   with_alpha(kFit, 0.6), 0.8, 2));
  top.series.push_back(
      line_series(curve.x, curve.band_hi, "", with_alpha(kFit, 0.6), 0.8, 2));
}

// The hybrid model's prediction (Eq. 3.49) over the fitted alpha range;
// its phase is 0 (alpha is measured from x_1).
void add_model_series(const FitResult& result, Panel& top) {
  const DirectionModel& m = *result.model;
  const LawFit& fit = result.fit;
  const double a_lo = *std::min_element(fit.x.begin(), fit.x.end());
  const double a_hi = *std::max_element(fit.x.begin(), fit.x.end());
  std::vector<double> mx, my;
  for (int i = 0; i <= kSteps; ++i) {
    const double x = a_lo + (a_hi - a_lo) * i / kSteps;
    mx.push_back(x);
    my.push_back(m.amplitude_deg * std::cos(x * M_PI / 180.0));
  }
  top.series.push_back(line_series(
      mx, my,
      fmt::format("hybrid model (Eq. 3.49): δ = {:.3g} cos α, |C1C2| = "
                  "{:.3g} mm (model file)",
                  m.amplitude_deg, m.contact_distance_mm),
      kModel, 2, 3));
}

// The haptic map's identity line, and Tr_H two elements a legend line
// (text-only entries): the whole equation is too wide for one.
void add_map_series(const FitResult& result, const FitCurve& curve,
                    Panel& top) {
  top.series.push_back(line_series(
      curve.x, curve.mean,
      "observed = fitted, " + law_form(result) + " (95 % intervals):", kFit, 2,
      1));
  const auto& p = result.fit.params;
  for (size_t k = 0; k < p.size(); k += 2) {
    std::string text;
    for (size_t m = k; m < std::min(k + 2, p.size()); ++m) {
      text += (m > k ? ",   " : "") + param_text(result, m);
    }
    Series entry = line_series({}, {}, text, kFit, 1, 1);
    entry.line = false;
    top.series.push_back(entry);
  }
}

// The force balance's reference: the thumb's force equal to the sum of
// the index and ring fingers' (Fig. 4.31).
void add_identity_series(const FitCurve& curve, Panel& top) {
  const std::vector<double> ends{curve.x.front(), curve.x.back()};
  top.series.push_back(line_series(
      ends, ends,
      "identity PDC_th = PDC_ff + PDC_rf (thesis: thumb ≈ index + ring)",
      {0, 0, 0, 0.75}, 1.5, 3));
}

// The top panel: pushes, band, data, fit, model or map legend, in the
// drawing (and legend) order.
Panel fit_panel(const FitResult& result, const std::vector<double>& xs,
                double lo, double hi) {
  const LawFit& fit = result.fit;
  const bool map = result.law == "haptic_map";
  Panel top;
  // Inside the panel, over headroom added above the data: a legend below
  // would be too wide for the equations with their intervals.
  top.legend = LegendPlace::kTopLeft;
  add_push_series(result, top);
  const FitCurve curve = fit_curve(result, lo, hi);
  if (!map) add_band(curve, top);
  const std::string data_label =
      result.by_means ? fmt::format("mean per {} ({} points)",
                                    column_symbol(result.x).symbol, fit.n)
                      : fmt::format("pushes used (n = {}, {} left out)", fit.n,
                                    result.left_out);
  top.series.push_back(dot_series(xs, fit.y, data_label, kData, 4));
  if (!map) {
    top.series.push_back(line_series(
        curve.x, curve.mean, "fit: " + equation_text(result), kFit, 2, 1));
  }
  if (result.model) add_model_series(result, top);
  if (result.law == "force_balance") add_identity_series(curve, top);
  if (map) add_map_series(result, curve, top);
  top.x_label = map ? "fitted δ [deg]" : axis_label(result.x);
  top.y_label = axis_label(result.y);
  return top;
}

Panel residual_panel(const FitResult& result, const std::vector<double>& xs,
                     const std::string& x_label) {
  const LawFit& fit = result.fit;
  Panel bottom;
  bottom.legend = LegendPlace::kNone;
  bottom.series.push_back(dot_series(xs, fit.residuals, "", kData, 4));
  bottom.lines.push_back({0.0, false, {0, 0, 0, 0.6}, 2, ""});
  bottom.x_label = x_label;
  bottom.y_label = fmt::format("residual [{}]", column_symbol(result.y).unit);
  bottom.title = fmt::format("residuals (sd {} {}, R² = {:.4g})",
                             signed_number(fit.resid_sd),
                             column_symbol(result.y).unit, fit.r2);
  return bottom;
}

// The y range of the top panel's series within [lo, hi], with headroom
// above for the legend.
std::pair<double, double> y_range(const Panel& top, double lo, double hi) {
  double ylo = std::numeric_limits<double>::infinity(), yhi = -ylo;
  for (const Series& s : top.series) {
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (s.x[i] < lo || s.x[i] > hi || !std::isfinite(s.y[i])) continue;
      ylo = std::min(ylo, s.y[i]);
      yhi = std::max(yhi, s.y[i]);
    }
  }
  const double span = yhi - ylo > 0 ? yhi - ylo : 1.0;
  return std::make_pair(ylo - 0.05 * span, yhi + 0.5 * span);
}

// The subtitle: what was fitted how, and the derived quantities.
std::string fit_subtitle(const FitResult& result) {
  const bool map = result.law == "haptic_map";
  std::string sub = fmt::format(
      "{}, loss {}{}; {}[intervals]: 95 %, t with {} dof",
      result.by_means ? "fit over the per-distance means"
                      : "fit over all pushes",
      result.loss,
      result.loss != "l2" ? fmt::format(" (scale {:.3g})", result.loss_scale)
                          : "",
      map ? "" : "band and ", result.fit.dof);
  for (const DerivedQuantity& d : result.derived) {
    sub += (&d == &result.derived.front() ? "\n" : "; ") + derived_text(d);
  }
  return sub;
}

}  // namespace

void plot_fit(const std::string& png_path, const FitResult& result,
              const FitContext& context) {
  const bool map = result.law == "haptic_map";
  // The x axis: the law's variable, or for the haptic map the fitted delta
  // (observed against fitted).
  const std::vector<double> xs = map ? result.fitted : result.fit.x;
  const auto [lo, hi] = x_range(xs, result.push_x);
  Panel top = fit_panel(result, xs, lo, hi);
  Panel bottom = residual_panel(result, xs, top.x_label);
  top.x_range = bottom.x_range = std::make_pair(lo, hi);
  top.y_range = y_range(top, lo, hi);

  Figure fig(png_path, 1150, 1000, 2, 1);
  std::string where;
  if (result.theta_deg)
    where = fmt::format(", θ = {} deg, P_l = {} mm",
                        signed_number(*result.theta_deg),
                        signed_number(*result.distance_mm));
  fig.set_title(
      fmt::format("{} — {}: {} against {}{}", context.session, law_name(result),
                  column_symbol(result.y).symbol,
                  map ? "pk1, pk2, pk4" : column_symbol(result.x).symbol,
                  where),
      fit_subtitle(result));
  fig.draw(0, top);
  fig.draw(1, bottom);
  fig.finish();
}

namespace {

const Color kRotError{110, 110, 110};

// One quantity of the attitude figure: its pushes, its mean per P_l joined
// as the thesis draws it, and its fitted line with the 95 % band.
void add_attitude_series(const FitResult& result, const Color& color, double lo,
                         double hi, Panel& panel) {
  const std::string symbol = column_symbol(result.y).symbol;
  const std::vector<double>& px =
      result.by_means ? result.push_x : result.fit.x;
  const std::vector<double>& py =
      result.by_means ? result.push_y : result.fit.y;
  const GroupMeans means = means_by_x(px, py);
  const FitCurve curve = fit_curve(result, lo, hi);
  Polygon band;
  band.x = curve.x;
  band.y = curve.band_lo;
  band.x.insert(band.x.end(), curve.x.rbegin(), curve.x.rend());
  band.y.insert(band.y.end(), curve.band_hi.rbegin(), curve.band_hi.rend());
  band.fill = with_alpha(color, 0.15);
  panel.polygons.push_back(band);
  panel.series.push_back(
      dot_series(px, py, fmt::format("{} per push ({})", symbol, px.size()),
                 with_alpha(color, 0.45), 2.5));
  Series mean = dot_series(means.x, means.mean,
                           fmt::format("{} mean per P_l", symbol), color, 4.5);
  mean.line = true;
  mean.width = 2;
  panel.series.push_back(mean);
  panel.series.push_back(
      line_series(curve.x, curve.mean,
                  "fit (95 % band): " + equation_text(result), color, 1.2, 2));
}

}  // namespace

void plot_attitude(const std::string& png_path, const FitResult& delta,
                   const FitResult& rot_err, const FitContext& context) {
  std::vector<double> xs = delta.fit.x;
  xs.insert(xs.end(), rot_err.fit.x.begin(), rot_err.fit.x.end());
  std::vector<double> pushes = delta.push_x;
  pushes.insert(pushes.end(), rot_err.push_x.begin(), rot_err.push_x.end());
  const auto [lo, hi] = x_range(xs, pushes);
  Panel panel;
  panel.legend = LegendPlace::kTopLeft;
  add_attitude_series(delta, kFit, lo, hi, panel);
  add_attitude_series(rot_err, kRotError, lo, hi, panel);
  panel.lines.push_back({0.0, false, {0, 0, 0, 0.5}, 1, ""});
  panel.x_label = axis_label("distance_mm");
  panel.y_label = "rotation δ about V_r', rotational error ε [deg]";
  panel.x_range = std::make_pair(lo, hi);
  const auto [ylo, yhi] = y_range(panel, lo, hi);
  panel.y_range = std::make_pair(std::min(ylo, 0.0), yhi);
  Figure fig(png_path, 1150, 800);
  fig.set_title(
      fmt::format("{} — change in the object's attitude (Fig. 4.33): δ and ε "
                  "against P_l",
                  context.session),
      fmt::format(
          "ε = sqrt(max(0, |V_r|² − δ²)): the rotation off the "
          "expected axis V_r'; fits {}, bands 95 %",
          delta.by_means ? "over the per-distance means" : "over all pushes"));
  fig.draw(0, panel);
  fig.finish();
}

void plot_comparison(const std::string& png_path,
                     const std::vector<const FitResult*>& fits) {
  Panel panel;
  panel.legend = LegendPlace::kTopLeft;
  panel.x_label = "rotation |δ| about V_r' [deg]";
  panel.y_label = "position error |Δp| [mm]";
  double x_hi = 0, y_hi = 0;
  std::string sub;
  for (size_t k = 0; k < fits.size(); ++k) {
    const FitResult& f = *fits[k];
    const ComparisonData& d = *f.comparison;
    const Color color = palette_color(static_cast<int>(k));
    // Each manipulation (sequence) as one path through its pushes.
    for (const ManipulationMaximum& m : d.result.manipulations) {
      std::vector<double> x, y;
      for (size_t i = 0; i < d.rotation_deg.size(); ++i) {
        if ((d.sequence.empty() ? "" : d.sequence[i]) != m.sequence) continue;
        if (std::isnan(d.rotation_deg[i]) || std::isnan(d.trans_mm[i]))
          continue;
        x.push_back(d.rotation_deg[i]);
        y.push_back(d.trans_mm[i]);
        x_hi = std::max(x_hi, x.back());
        y_hi = std::max(y_hi, y.back());
      }
      Series s =
          dot_series(x, y,
                     &m == &d.result.manipulations.front()
                         ? fmt::format("{}: pushes, one line per sequence", f.y)
                         : "",
                     with_alpha(color, 0.7), 3);
      s.line = true;
      s.width = 0.8;
      panel.series.push_back(s);
    }
    std::vector<double> mx, my;
    for (const ManipulationMaximum& m : d.result.manipulations) {
      if (!m.position_error_mm) continue;
      mx.push_back(m.max_rotation_deg);
      my.push_back(*m.position_error_mm);
    }
    panel.series.push_back(dot_series(
        mx, my, fmt::format("{}: maximum of each sequence", f.y), color, 7));
    // The mean error per degree as a line through the origin.
    const FitParameter& per = f.fit.params[2];
    if (std::isfinite(per.value)) {
      const double end = f.fit.params[0].value * 1.08;
      panel.series.push_back(line_series(
          {0.0, end}, {0.0, per.value * end},
          fmt::format("{}: mean {}", f.y, param_text(f, 2)), color, 1.5, 2));
    }
    sub += fmt::format("{}{}", k ? "\n" : "", equation_text(f));
  }
  panel.x_range = std::make_pair(0.0, std::max(1.0, x_hi * 1.1));
  panel.y_range = std::make_pair(0.0, std::max(0.5, y_hi * 1.6));
  Figure fig(png_path, 1150, 800);
  fig.set_title(
      "Manipulation comparison (Table 4.2): position error against rotation",
      sub);
  fig.draw(0, panel);
  fig.finish();
}

}  // namespace pushlab
