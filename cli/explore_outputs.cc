// campaigns.csv, regret.csv, summary.csv, truth.csv and explore.json of
// `pushlab explore` (docs/cli.md).

#include <nlohmann/json.hpp>

#include "explore.h"
#include "pushlab/io/csv_writer.h"
#include "pushlab/stats/resampling.h"
#include "reward_options.h"

namespace pushlab {
namespace {

nlohmann::json optional_json(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json cell_json(const DirectionLattice& lattice, size_t cell,
                         double value) {
  const Eigen::Vector3d c = lattice.command(cell);
  return {{"theta_deg", c[0]},
          {"alpha_deg", c[1]},
          {"distance_mm", c[2]},
          {"value", value}};
}

}  // namespace

std::string campaigns_csv(const std::vector<StrategyResult>& results,
                          const ExploreContext& context) {
  CsvWriter w({"strategy", "run", "found_at", "final_theta_deg",
               "final_alpha_deg", "final_regret"});
  for (const StrategyResult& r : results) {
    for (size_t run = 0; run < r.campaigns.size(); ++run) {
      const Campaign& c = r.campaigns[run];
      const Eigen::Vector3d last =
          context.settings.lattice.command(c.believed.back());
      w.cell(strategy_key(r.strategy)).cell(static_cast<long long>(run));
      w.cell(c.found_at ? std::optional<double>(*c.found_at) : std::nullopt);
      w.cell(last[0]).cell(last[1]).cell(c.regret.back());
      w.end_row();
    }
  }
  return w.text();
}

std::string regret_csv(const std::vector<StrategyResult>& results) {
  CsvWriter w({"strategy", "pushes", "regret_median", "regret_p2_5",
               "regret_p97_5", "regret_mean", "within_one_cell"});
  for (const StrategyResult& r : results) {
    const size_t budget = r.campaigns.front().regret.size();
    for (size_t n = 0; n < budget; ++n) {
      std::vector<double> regret;
      double sum = 0;
      for (const Campaign& c : r.campaigns) {
        regret.push_back(c.regret[n]);
        sum += c.regret[n];
      }
      long within = 0;
      for (const Campaign& c : r.campaigns)
        within += c.found_at && *c.found_at <= static_cast<int>(n + 1);
      w.cell(strategy_key(r.strategy)).cell(static_cast<long long>(n + 1));
      w.cell(percentile(regret, 0.5)).cell(percentile(regret, 0.025));
      w.cell(percentile(regret, 0.975));
      w.cell(sum / static_cast<double>(regret.size()));
      w.cell(static_cast<double>(within) /
             static_cast<double>(r.campaigns.size()));
      w.end_row();
    }
  }
  return w.text();
}

std::string summary_csv(const std::vector<StrategyResult>& results,
                        const ExploreContext& context) {
  CsvWriter w({"strategy", "runs", "found", "median_pushes", "ci_low",
               "ci_high", "budget", "cells"});
  for (const StrategyResult& r : results) {
    w.cell(strategy_key(r.strategy)).cell(r.found.runs).cell(r.found.found);
    w.cell(r.found.median).cell(r.found.ci_low).cell(r.found.ci_high);
    w.cell(context.budget);
    w.cell(static_cast<long long>(context.settings.lattice.size()));
    w.end_row();
  }
  return w.text();
}

std::string truth_csv(const ExploreContext& context) {
  CsvWriter w({"theta_deg", "alpha_deg", "distance_mm", "r_total", "r_h",
               "r_total_noise_free", "r_h_noise_free"});
  const DirectionLattice& lattice = context.settings.lattice;
  for (size_t c = 0; c < lattice.size(); ++c) {
    const Eigen::Vector3d x = lattice.command(c);
    w.cell(x[0]).cell(x[1]).cell(x[2]);
    w.cell(context.truth.combined[c]).cell(context.truth.haptic[c]);
    w.cell(context.truth.combined_noise_free[c]);
    w.cell(context.truth.haptic_noise_free[c]);
    w.end_row();
  }
  return w.text();
}

std::string explore_json(const std::vector<StrategyResult>& results,
                         const ExploreContext& context) {
  const ExploreSettings& s = context.settings;
  const ExploreTruth& t = context.truth;
  nlohmann::json j;
  j["simulator"] = context.simulator;
  j["settings"] = reward_settings_json(s.rewards);
  j["lattice"] = {{"theta_deg", s.lattice.thetas},
                  {"alpha_deg", s.lattice.alphas},
                  {"distance_mm", s.lattice.distances},
                  {"cells", s.lattice.size()}};
  j["truth"] = {{"best", cell_json(s.lattice, t.best, t.combined[t.best])},
                {"haptic_best",
                 cell_json(s.lattice, t.haptic_best, t.haptic[t.haptic_best])},
                {"haptic_best_cells_from_best",
                 s.lattice.cell_distance(t.best, t.haptic_best)}};
  j["campaign"] = {{"budget", context.budget},
                   {"initial", s.initial},
                   {"runs", s.runs},
                   {"seed", s.seed},
                   {"noise", s.noise},
                   {"residual_sd",
                    {{"visual", s.residual_sd[0]},
                     {"pk1", s.residual_sd[1]},
                     {"pk2", s.residual_sd[2]},
                     {"pk4", s.residual_sd[3]}}},
                   {"noise_source",
                    {{"visual", context.noise_source[0]},
                     {"pk1", context.noise_source[1]},
                     {"pk2", context.noise_source[2]},
                     {"pk4", context.noise_source[3]}}}};
  nlohmann::json strategies = nlohmann::json::object();
  for (const StrategyResult& r : results) {
    strategies[strategy_key(r.strategy)] = {
        {"runs", r.found.runs},
        {"found", r.found.found},
        {"median_pushes", optional_json(r.found.median)},
        {"ci",
         {optional_json(r.found.ci_low), optional_json(r.found.ci_high)}}};
  }
  j["strategies"] = strategies;
  return j.dump(2) + "\n";
}

}  // namespace pushlab
