#pragma once

// Shared by the files of `pushlab fit` (docs/cli.md): its outputs and
// figures of the fitted laws (pushlab/models/law_fits.h).

#include <optional>
#include <string>
#include <vector>

#include "pushlab/models/fit_result.h"

namespace pushlab {

struct FitContext {
  std::string session;  // titles
  std::string input;    // the pushes.csv
};

// A column's thesis symbol ("P_l"), its axis label without the unit
// ("push distance P_l") and unit ("mm"); a parameter's symbol and unit.
struct ColumnSymbol {
  std::string symbol, label, unit;
};
ColumnSymbol column_symbol(const std::string& column);
// "push distance P_l [mm]".
std::string axis_label(const std::string& column);
ColumnSymbol param_symbol(const FitResult& fit, size_t k);

// The one form of a value in stdout, fits.json and the legends: "b = −10.6
// [−11.8, −9.39] counts/s" (3 significant digits, the interval signed; an
// unbounded end is ±∞; none when has_interval is false).
std::string signed_number(double value);
std::string value_text(const std::string& symbol, double value,
                       std::optional<double> ci_low,
                       std::optional<double> ci_high, const std::string& unit,
                       bool has_interval = true);
std::string param_text(const FitResult& fit, size_t k);
std::string derived_text(const DerivedQuantity& quantity);
// The law in symbols: "pk1 = a·P_l + b".
std::string law_form(const FitResult& fit);
// The law and its parameters: "pk1 = a·P_l + b; a = 3.79 [3.7, 3.88]
// counts/s per mm, b = −10.6 [−11.8, −9.39] counts/s".
std::string equation_text(const FitResult& fit);

std::string fits_csv(const std::vector<FitResult>& fits);
std::string fits_json(const std::vector<FitResult>& fits,
                      const std::vector<std::string>& skipped,
                      const FitContext& context);

// OUT/<law>_<y>.png: data, fit, 95 % band, residual panel.
void plot_fit(const std::string& png_path, const FitResult& fit,
              const FitContext& context);
// OUT/distance_attitude.png: δ and the rotational error ε against P_l
// together, pushes, means per P_l and both fits (Fig. 4.33).
void plot_attitude(const std::string& png_path, const FitResult& delta,
                   const FitResult& rot_err, const FitContext& context);
// OUT/comparison_trans_mm.png: position error against rotation of every
// compared manipulation, the maxima marked (Table 4.2).
void plot_comparison(const std::string& png_path,
                     const std::vector<const FitResult*>& fits);

}  // namespace pushlab
