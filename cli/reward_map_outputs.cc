// The CSV and JSON files of `pushlab reward-map` (docs/cli.md).

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>

#include "pushlab/io/csv_writer.h"
#include "pushlab/stats/correlation.h"
#include "reward_map.h"
#include "reward_options.h"

namespace pushlab {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

nlohmann::json point_json(double theta, double alpha, double value) {
  return {{"theta_deg", theta}, {"alpha_deg", alpha}, {"value", value}};
}

nlohmann::json grid_point_json(const GridPoint& p) {
  nlohmann::json j = point_json(p.x, p.y, p.value);
  j["on_border"] = p.on_border;
  return j;
}

// The sub-grid optimum with its bootstrap sd and 95 % interval per axis
// (null where there is none, and ci_reason says why).
nlohmann::json subgrid_json(const SubgridOptimum& s) {
  nlohmann::json j = point_json(s.x, s.y, s.value);
  j["model"] = s.model;
  j["cells"] = s.cells;
  std::string reason =
      s.spread ? s.spread->reason : "no bootstrap (--bootstrap 0)";
  auto axis = [&](const char* name, const std::optional<AxisSpread>& a) {
    j[std::string(name) + "_sd"] = a ? nlohmann::json(a->sd) : nullptr;
    j[std::string(name) + "_ci"] =
        a ? nlohmann::json{a->ci_low, a->ci_high} : nlohmann::json(nullptr);
    if (!a && reason.empty()) {
      reason = fmt::format("the {} fit does not estimate {}", s.model, name);
    }
  };
  axis("theta", s.spread ? s.spread->x : std::nullopt);
  axis("alpha", s.spread ? s.spread->y : std::nullopt);
  if (s.spread) {
    j["bootstrap"] = {{"resamples", s.spread->resamples},
                      {"seed", s.spread->seed},
                      {"same_cell", s.spread->same_cell}};
  }
  if (!reason.empty()) j["ci_reason"] = reason;
  return j;
}

// `extra`: a last column of text per row (none when empty).
std::string matrix_csv(const std::vector<std::string>& names,
                       const Eigen::MatrixXd& matrix,
                       const std::string& extra_name = "",
                       const std::vector<std::string>& extra = {}) {
  std::vector<std::string> header{"variable"};
  header.insert(header.end(), names.begin(), names.end());
  if (!extra_name.empty()) header.push_back(extra_name);
  CsvWriter w(header);
  for (size_t i = 0; i < names.size(); ++i) {
    w.cell(names[i]);
    // NaN (undefined) is written as an empty field by format_number.
    for (size_t j = 0; j < names.size(); ++j) w.cell(matrix(i, j));
    if (!extra_name.empty()) w.cell(extra[i]);
    w.end_row();
  }
  return w.text();
}

// The pairs of `names` that are related by their definitions
// (DiagramColumns::by_construction).
std::vector<std::pair<size_t, size_t>> by_construction_pairs(
    const std::vector<std::string>& names, const Vec3& expected_axis) {
  auto at = [&](const std::string& name) -> std::optional<size_t> {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) return std::nullopt;
    return static_cast<size_t>(it - names.begin());
  };
  std::vector<std::pair<std::string, std::string>> related{
      {"pk1_plus_pk2", "pk1"}, {"pk1_plus_pk2", "pk2"}};
  const char* const components[3] = {"vr_x", "vr_y", "vr_z"};
  for (int k = 0; k < 3; ++k) {
    if (std::fabs(expected_axis[k]) >= 0.5)
      related.push_back({"delta_deg", components[k]});
  }
  std::vector<std::pair<size_t, size_t>> pairs;
  for (const auto& [a, b] : related) {
    const auto i = at(a), j = at(b);
    if (i && j) pairs.push_back({*i, *j});
  }
  return pairs;
}

}  // namespace

const char* left_out_reason(RewardKind kind) {
  switch (kind) {
    case RewardKind::kHaptic:
      return "pk1, pk2 or pk4 missing (empty, or haptic_ok = 0)";
    case RewardKind::kVisual:
      return "V_r missing (vr_x, vr_y or vr_z empty, or visual_ok = 0)";
    default:
      return "R_H or R_V missing";
  }
}

std::string reward_grid_csv(const RewardMap& map) {
  CsvWriter w({"theta_deg", "alpha_deg", "n", "r_h", "r_h_sd", "r_v", "r_v_sd",
               "r_total", "r_total_sd", "n_h", "n_v", "n_total"});
  for (const RewardCell& c : map.cells) {
    w.cell(c.theta_deg).cell(c.alpha_deg).cell(static_cast<long long>(c.n));
    for (const Summary& s : c.reward) w.cell(s.mean).cell(s.sd);
    for (const Summary& s : c.reward) w.cell(static_cast<long long>(s.n));
    w.end_row();
  }
  return w.text();
}

std::string best_json(const RewardMap& map, const MapContext& context) {
  const RewardSettings& s = map.settings;
  nlohmann::json j;
  j["session"] = context.session;
  j["distance_mm"] = map.distance_mm;
  j["settings"] = reward_settings_json(s);
  nlohmann::json pushes = {{"total", map.pushes.size()},
                           {"cells", map.cells.size()}};
  for (RewardKind kind : kRewardKinds) {
    pushes[reward_key(kind)] = {{"used", map.used[index_of(kind)]},
                                {"left_out", map.left_out(kind)},
                                {"left_out_reason", left_out_reason(kind)}};
  }
  j["pushes"] = pushes;
  for (RewardKind kind : kRewardKinds) {
    const RewardOptimum& o = map.optimum[index_of(kind)];
    nlohmann::json r;
    // Every reward has at least one push here: the command stops earlier
    // (exit 2) when one has none.
    r["grid"] = grid_point_json(*o.grid);
    r["subgrid"] = subgrid_json(o.subgrid);
    nlohmann::json maxima = nlohmann::json::array();
    for (const GridPoint& p : o.local_maxima) {
      maxima.push_back(grid_point_json(p));
    }
    r["local_maxima"] = maxima;
    // Cells whose pushes all lack this reward: drawn as missing.
    nlohmann::json without = nlohmann::json::array();
    for (const RewardCell& c : map.cells) {
      if (c.reward[index_of(kind)].mean) continue;
      without.push_back(
          {{"theta_deg", c.theta_deg}, {"alpha_deg", c.alpha_deg}, {"n", c.n}});
    }
    r["cells_without_value"] = without;
    j[reward_key(kind)] = r;
  }
  return j.dump(2) + "\n";
}

std::string sensitivity_csv(const std::vector<SensitivityResult>& results) {
  CsvWriter w({"member", "pk1_ref", "pk2_ref", "pk4_ref", "haptic_theta_deg",
               "haptic_alpha_deg", "haptic_value", "combined_theta_deg",
               "combined_alpha_deg", "combined_value", "haptic_moved",
               "combined_moved", "combined_shift_cells",
               "haptic_max_near_base_best"});
  for (const SensitivityResult& r : results) {
    w.cell(r.member.name);
    for (double v : r.member.pk_ref) w.cell(v);
    for (RewardKind kind : {RewardKind::kHaptic, RewardKind::kCombined}) {
      const auto& g = r.map.optimum[index_of(kind)].grid;
      w.cell(g ? g->x : kNan).cell(g ? g->y : kNan).cell(g ? g->value : kNan);
    }
    w.cell(static_cast<long long>(r.haptic_moved))
        .cell(static_cast<long long>(r.combined_moved))
        .cell(static_cast<long long>(r.combined_shift))
        .cell(static_cast<long long>(r.haptic_maximum_near_base_best));
    w.end_row();
  }
  return w.text();
}

DiagramColumns diagram_columns(const std::vector<PushRow>& rows,
                               const Vec3& expected_axis) {
  struct Spec {
    const char* name;
    const char* symbol;
    const char* unit;
    std::function<double(const PushRow&)> value;
    double figure_scale = 1.0;
  };
  auto opt = [](const std::optional<double>& v) { return v.value_or(kNan); };
  auto vr = [](const PushRow& p, int k) { return p.vr ? (*p.vr)[k] : kNan; };
  // The figure shows V_r in degrees, as every angle; the CSVs keep rad.
  constexpr double kDeg = 180.0 / M_PI;
  const std::vector<Spec> specs{
      {"distance_mm", "P_l", "mm",
       [](const PushRow& p) { return p.distance_mm; }},
      {"theta_deg", "θ", "deg", [](const PushRow& p) { return p.theta_deg; }},
      {"alpha_deg", "α", "deg", [](const PushRow& p) { return p.alpha_deg; }},
      {"pk1", "pk1", "counts/s", [&](const PushRow& p) { return opt(p.pk1); }},
      {"pk2", "pk2", "counts/s", [&](const PushRow& p) { return opt(p.pk2); }},
      {"pk4", "pk4", "counts", [&](const PushRow& p) { return opt(p.pk4); }},
      {"pk1_plus_pk2", "pk1 + pk2", "counts/s",
       [](const PushRow& p) {
         return p.pk1 && p.pk2 ? *p.pk1 + *p.pk2 : kNan;
       }},
      {"vr_x", "V_x", "deg", [&](const PushRow& p) { return vr(p, 0); }, kDeg},
      {"vr_y", "V_y", "deg", [&](const PushRow& p) { return vr(p, 1); }, kDeg},
      {"vr_z", "V_z", "deg", [&](const PushRow& p) { return vr(p, 2); }, kDeg},
      {"delta_deg", "δ", "deg",
       [&](const PushRow& p) { return opt(p.delta_deg); }},
  };
  DiagramColumns out;
  for (const Spec& spec : specs) {
    std::vector<double> v;
    v.reserve(rows.size());
    double first = kNan;
    bool varies = false;
    for (const PushRow& p : rows) {
      v.push_back(spec.value(p));
      if (std::isnan(v.back())) continue;
      if (std::isnan(first)) first = v.back();
      varies = varies || v.back() != first;
    }
    if (!varies) {
      out.constant.push_back(spec.symbol);
      continue;
    }
    out.names.push_back(spec.name);
    out.symbols.push_back(spec.symbol);
    out.labels.push_back(fmt::format("{} [{}]", spec.symbol, spec.unit));
    out.values.push_back(std::move(v));
    out.figure_scale.push_back(spec.figure_scale);
  }
  out.by_construction = by_construction_pairs(out.names, expected_axis);
  return out;
}

CovarianceTables covariance_tables(const DiagramColumns& columns) {
  const CorrelationMatrix c = correlation_matrix(columns.values);
  std::vector<std::string> built(columns.names.size());
  for (size_t i = 0; i < columns.names.size(); ++i) {
    for (size_t j = 0; j < columns.names.size(); ++j) {
      for (const auto& [a, b] : columns.by_construction) {
        if ((a == i && b == j) || (a == j && b == i)) {
          built[i] += (built[i].empty() ? "" : ";") + columns.names[j];
        }
      }
    }
  }
  return {columns.names, matrix_csv(columns.names, c.covariance),
          matrix_csv(columns.names, c.correlation, "by_construction", built)};
}

}  // namespace pushlab
