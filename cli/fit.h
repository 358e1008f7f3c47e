#pragma once

// Shared by the files of `pushlab fit` (docs/cli.md): one fitted law as the
// outputs and figures see it.

#include <optional>
#include <string>
#include <vector>

#include "pushlab/models/bootstrap.h"
#include "pushlab/models/law_fit.h"
#include "pushlab/models/manipulation_comparison.h"

namespace pushlab {

// A derived quantity of a fit (docs/methods.md 3): best alpha = phi, contact
// distance P_l / A. ci_high is none when unbounded.
struct DerivedQuantity {
  std::string name, unit, equation;
  double value = 0, se = 0;
  std::optional<double> ci_low, ci_high;
};

// fit --model: the hybrid model's direction law (Eq. 3.49) for the model
// file's contacts at the fitted group's P_l, beside the fitted one.
struct DirectionModel {
  std::string file;
  double amplitude_deg = 0, phase_deg = 0;
  double contact_distance_mm = 0;  // |C1 C2| of the model
  double distance_mm = 0;          // S_p = the fitted group's P_l
};

// The comparison law (Table 4.2): one manipulation table's maxima, and the
// pushes behind them for the figure.
struct ComparisonData {
  std::string table;  // the pushes.csv
  ManipulationComparison result;
  std::vector<long> line;  // file line of each push (PushRow::line)
  std::vector<double> rotation_deg, trans_mm;  // |delta|, per push
  std::vector<std::string> sequence;           // per push; empty: none
};

struct FitResult {
  std::string law;   // distance, direction, haptic_map, comparison
  std::string x, y;  // column names of fits.csv
  std::string loss;  // l2, huber, cauchy
  bool by_means = false;
  LawFit fit;
  long left_out = 0;  // pushes without a value for x or y
  double loss_scale = 0;
  // Direction law: the (theta, P_l) group fitted, and the others.
  std::optional<double> theta_deg, distance_mm;
  std::vector<std::string> notes;
  std::vector<DerivedQuantity> derived;
  // Every push's (x, y) behind a fit over means, drawn in grey.
  std::vector<double> push_x, push_y;
  std::vector<std::string> push_sequence;  // per push point; empty: none
  std::vector<double> fitted;              // haptic map: fitted delta per point
  std::optional<BootstrapResult> bootstrap;  // --bootstrap N
  std::optional<DirectionModel> model;       // direction law, --model
  std::optional<ComparisonData> comparison;  // law comparison
};

struct FitContext {
  std::string session;  // titles
  std::string input;    // the pushes.csv
};

std::string fits_csv(const std::vector<FitResult>& fits);
std::string fits_json(const std::vector<FitResult>& fits,
                      const std::vector<std::string>& skipped,
                      const FitContext& context);
// "pk1 = 3.79 [3.70, 3.88] distance_mm - 10.8 [...]"-style equation.
std::string equation_text(const FitResult& fit);

// OUT/<law>_<y>.png: data, fit, 95 % band, residual panel.
void plot_fit(const std::string& png_path, const FitResult& fit,
              const FitContext& context);
// OUT/comparison_trans_mm.png: position error against rotation of every
// compared manipulation, the maxima marked (Table 4.2).
void plot_comparison(const std::string& png_path,
                     const std::vector<const FitResult*>& fits);

}  // namespace pushlab
