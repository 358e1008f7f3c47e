#pragma once

// One fitted law of chapters 3 and 4 as its outputs and figures see it
// (docs/cli.md "pushlab fit", docs/methods.md sections 3 and 5).

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pushlab/models/bootstrap.h"
#include "pushlab/models/law_fit.h"
#include "pushlab/models/manipulation_comparison.h"

namespace pushlab {

// A derived quantity of a fit (docs/methods.md 3): best alpha = phi, contact
// distance P_l / A. ci_high is none when unbounded. `symbol` is the
// thesis's ("best α = φ"), `name` the key of fits.json.
struct DerivedQuantity {
  std::string name, symbol, unit, equation;
  double value = 0, se = 0;
  std::optional<double> ci_low, ci_high;
};

// The hybrid model's direction law (Eq. 3.49) for a model file's contacts at
// the fitted group's P_l, beside the fitted one.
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
  // distance, direction, stiffness, force_balance, haptic_map, comparison
  std::string law;
  std::string x, y;  // column names of fits.csv
  std::string loss;  // l2, huber, cauchy
  bool by_means = false;
  LawFit fit;
  long left_out = 0;  // pushes without a value for x or y
  double loss_scale = 0;
  // Direction law: the (theta, P_l) group fitted, and the others.
  std::optional<double> theta_deg, distance_mm;
  // The (theta_deg, distance_mm) groups that could have been fitted but had
  // fewer pushes; a program says how its user picks one of them.
  std::vector<std::pair<double, double>> unfitted_groups;
  std::vector<std::string> notes;
  std::vector<DerivedQuantity> derived;
  // Every push's (x, y) behind a fit over means, drawn in grey.
  std::vector<double> push_x, push_y;
  std::vector<std::string> push_sequence;  // per push point; empty: none
  std::vector<double> fitted;              // haptic map: fitted delta per point
  std::optional<BootstrapResult> bootstrap;  // add_bootstrap
  std::optional<DirectionModel> model;       // direction law, add_model
  std::optional<ComparisonData> comparison;  // law comparison
};

}  // namespace pushlab
