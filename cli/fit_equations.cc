// How `pushlab fit` writes its laws (docs/cli.md): the thesis's symbols and
// units of each column and parameter, and the equation text that stdout,
// fits.json and the figures' legends share. Every value is written with its
// own signed 95 % interval, "b = −10.6 [−11.8, −9.39] counts/s", so that the
// interval of a negative term reads the same as fits.csv's.

#include <fmt/format.h>

#include <cmath>
#include <map>

#include "fit.h"

namespace pushlab {
namespace {

const std::map<std::string, ColumnSymbol>& column_symbols() {
  static const std::map<std::string, ColumnSymbol> symbols{
      {"distance_mm", {"P_l", "push distance P_l", "mm"}},
      {"alpha_deg", {"α", "push angle α", "deg"}},
      {"pk1", {"pk1", "PDC rising speed pk1", "counts/s"}},
      {"delta_deg", {"δ", "rotation δ about V_r'", "deg"}},
      {"rot_err_deg", {"ε", "rotational error ε (off V_r')", "deg"}},
      {"trans_mm", {"|Δp|", "position change |Δp|", "mm"}},
      {"spring_disp_mm", {"x", "spring finger displacement x", "mm"}},
      {"spring_pdc", {"PDC", "spring finger zeroed PDC", "counts"}},
      {"th_pdc_peak", {"PDC_th", "thumb peak zeroed PDC_th", "counts"}},
      {"ff_pdc_peak+rf_pdc_peak",
       {"PDC_ff + PDC_rf", "index + ring peak zeroed PDC_ff + PDC_rf",
        "counts"}},
  };
  return symbols;
}

// The slope's unit: y's per x's, none when they are the same.
std::string per(const std::string& y_unit, const std::string& x_unit) {
  return y_unit == x_unit ? "" : y_unit + " per " + x_unit;
}

// The comparison's parameters (Table 4.2).
ColumnSymbol comparison_param(const std::string& name) {
  if (name == "max_rotation_deg") return {"|δ|max", "", "deg"};
  if (name == "position_error_mm") return {"|Δp| at |δ|max", "", "mm"};
  return {"|Δp| / |δ|", "", "mm per deg"};
}

// The haptic map's elements: Tr_H = [t1, t2, t4, t0] over [pk1, pk2, pk4, 1].
ColumnSymbol haptic_map_param(const std::string& name) {
  if (name == "pk1") return {"t1", "", "deg per counts/s"};
  if (name == "pk2") return {"t2", "", "deg per counts/s"};
  if (name == "pk4") return {"t4", "", "deg per count"};
  return {"t0", "", "deg"};
}

}  // namespace

ColumnSymbol column_symbol(const std::string& column) {
  const auto it = column_symbols().find(column);
  return it == column_symbols().end() ? ColumnSymbol{column, column, ""}
                                      : it->second;
}

std::string axis_label(const std::string& column) {
  const ColumnSymbol s = column_symbol(column);
  return s.unit.empty() ? s.label : s.label + " [" + s.unit + "]";
}

ColumnSymbol param_symbol(const FitResult& result, size_t k) {
  const std::string& name = result.fit.params[k].name;
  if (result.law == "comparison") return comparison_param(name);
  if (result.law == "haptic_map") return haptic_map_param(name);
  if (result.law == "direction") {
    if (name == "amplitude") return {"A", "", "deg"};
    if (name == "phase_deg") return {"φ", "", "deg"};
    return {"c", "", "deg"};
  }
  const std::string y_unit = column_symbol(result.y).unit;
  const bool stiffness = result.law == "stiffness";  // the thesis's k, c
  if (name == "slope")
    return {stiffness ? "k" : "a", "",
            per(y_unit, column_symbol(result.x).unit)};
  return {stiffness ? "c" : "b", "", y_unit};
}

std::string signed_number(double value) {
  if (std::isnan(value)) return "missing";  // e.g. no trans_mm at a maximum
  if (std::isinf(value)) return value > 0 ? "∞" : "−∞";
  // Three significant digits: as the thesis writes its laws; U+2212 minus.
  const std::string text = fmt::format("{:.3g}", value + 0.0);
  return text[0] == '-' ? "−" + text.substr(1) : text;
}

std::string value_text(const std::string& symbol, double value,
                       std::optional<double> ci_low,
                       std::optional<double> ci_high, const std::string& unit,
                       bool has_interval) {
  std::string s = fmt::format("{} = {}", symbol, signed_number(value));
  // No interval to give (a single manipulation's maximum): the value alone.
  if (has_interval) {
    s += fmt::format(" [{}, {}]", signed_number(ci_low ? *ci_low : -INFINITY),
                     signed_number(ci_high ? *ci_high : INFINITY));
  }
  return unit.empty() ? s : s + " " + unit;
}

std::string param_text(const FitResult& result, size_t k) {
  const FitParameter& p = result.fit.params[k];
  const ColumnSymbol s = param_symbol(result, k);
  return value_text(s.symbol, p.value, p.ci_low, p.ci_high, s.unit,
                    !std::isnan(p.ci_low) && !std::isnan(p.ci_high));
}

std::string derived_text(const DerivedQuantity& d) {
  return value_text(d.symbol, d.value, d.ci_low, d.ci_high, d.unit, true);
}

std::string law_form(const FitResult& result) {
  const std::string y = column_symbol(result.y).symbol;
  const std::string x = column_symbol(result.x).symbol;
  if (result.law == "direction")
    return result.fit.params.size() > 2 ? "δ = A·cos(α − φ) + c"
                                        : "δ = A·cos(α − φ)";
  if (result.law == "haptic_map")
    return "δ = Tr_H·[pk1, pk2, pk4, 1]ᵀ = t1·pk1 + t2·pk2 + t4·pk4 + t0";
  if (result.law == "comparison") return result.y;  // the manipulation
  if (result.law == "stiffness") return y + " = k·" + x + " + c";
  if (result.law == "force_balance") return y + " = a·(" + x + ") + b";
  return y + " = a·" + x + " + b";
}

std::string equation_text(const FitResult& result) {
  std::string s = law_form(result) + (result.law == "comparison" ? ": " : "; ");
  for (size_t k = 0; k < result.fit.params.size(); ++k)
    s += (k ? ", " : "") + param_text(result, k);
  return s;
}

}  // namespace pushlab
