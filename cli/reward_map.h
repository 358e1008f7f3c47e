#pragma once

// Shared by the files of `pushlab reward-map` (docs/cli.md): what the outputs
// and figures of one map need besides the map itself.

#include <string>
#include <vector>

#include "pushlab/io/push_table_reader.h"
#include "pushlab/rewards/reward_map.h"
#include "pushlab/rewards/sensitivity.h"

namespace pushlab {

// How a map is described in titles and stdout.
struct MapContext {
  std::string session;   // the table's session(s)
  std::string settings;  // "pitch thesis settings: pK' = [...], ..."
};

// Why a push has no value for a reward, for messages and best.json.
const char* left_out_reason(RewardKind kind);

// reward_grid.csv: theta_deg,alpha_deg,n,r_h,r_h_sd,r_v,r_v_sd,r_total,
// r_total_sd (docs/cli.md), then n_h,n_v,n_total: how many of the cell's n
// pushes each mean is over.
std::string reward_grid_csv(const RewardMap& map);
// best.json: per reward grid / subgrid / local_maxima (docs/cli.md), plus the
// settings and the counts of pushes used and left out.
std::string best_json(const RewardMap& map, const MapContext& context);
// sensitivity.csv: one row per pK' member with its best cells and whether
// they moved.
std::string sensitivity_csv(const std::vector<SensitivityResult>& results);
// covariance.csv and correlation.csv: square matrices with a leading
// "variable" column; empty where undefined. correlation.csv ends with a
// by_construction column: the variables (;-separated) that the row's
// correlates with by construction (docs/cli.md).
struct CovarianceTables {
  std::vector<std::string> names;
  std::string covariance_csv, correlation_csv;
};

// The covariance diagram's variables (Figs. 4.15, 4.28, 4.29) over `rows`,
// keeping only the columns that vary; NaN where a push lacks the feature.
struct DiagramColumns {
  std::vector<std::string> names;    // CSV names (pushes.csv's, pk1_plus_pk2)
  std::vector<std::string> symbols;  // the thesis's symbols: P_l, δ, V_z
  std::vector<std::string> labels;   // figure labels: symbol [unit]
  std::vector<std::vector<double>> values;  // in pushes.csv's units
  std::vector<double> figure_scale;         // figure value = value x scale
  std::vector<std::string> constant;        // symbols left out: constant
  // Index pairs into names whose correlation holds by construction:
  // pk1 + pk2 with pk1 and with pk2, and δ = V_r · V_r' with each component
  // V_k of V_r for which |V_r'_k| >= 0.5 (docs/methods.md section 2).
  std::vector<std::pair<size_t, size_t>> by_construction;
};
DiagramColumns diagram_columns(const std::vector<PushRow>& rows,
                               const Vec3& expected_axis);
CovarianceTables covariance_tables(const DiagramColumns& columns);

// Figures.
void plot_reward_heatmap(const std::string& png_path, const RewardMap& map,
                         RewardKind kind, const MapContext& context);
void plot_rotation_axes(const std::string& png_path, const RewardMap& map,
                        const MapContext& context);
void plot_covariance_diagram(const std::string& png_path,
                             const DiagramColumns& columns,
                             const MapContext& context, size_t pushes);
void plot_sensitivity_overview(const std::string& png_path,
                               const std::vector<SensitivityResult>& results,
                               const MapContext& context);

}  // namespace pushlab
