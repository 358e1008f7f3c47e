// suggest.csv, surrogate.csv and suggest.json of `pushlab suggest`
// (docs/cli.md).

#include <nlohmann/json.hpp>

#include "pushlab/io/csv_writer.h"
#include "reward_options.h"
#include "suggest.h"

namespace pushlab {
namespace {

// The mean reward of the pushes done at each cell, none where none.
std::vector<std::optional<double>> observed_means(
    const SearchObservations& obs, const DirectionLattice& lattice) {
  std::vector<double> sum(lattice.size(), 0);
  std::vector<long> n(lattice.size(), 0);
  for (Eigen::Index i = 0; i < obs.commands.rows(); ++i) {
    const auto c = lattice.find(obs.commands(i, 0), obs.commands(i, 1),
                                obs.commands(i, 2));
    if (!c) continue;
    sum[*c] += obs.rewards[i];
    ++n[*c];
  }
  std::vector<std::optional<double>> means(lattice.size());
  for (size_t c = 0; c < lattice.size(); ++c) {
    if (n[c] > 0) means[c] = sum[c] / static_cast<double>(n[c]);
  }
  return means;
}

nlohmann::json command_json(const Eigen::Vector3d& c) {
  return {{"theta_deg", c[0]}, {"alpha_deg", c[1]}, {"distance_mm", c[2]}};
}

nlohmann::json axis_json(const LatticeAxis& axis, const std::string& source) {
  return {{"min", axis.lo},
          {"max", axis.hi},
          {"step", axis.step},
          {"source", source}};
}

// One GP of the surrogate: what it models and its fit.
nlohmann::json gp_json(const DirectionSearch& search, size_t g) {
  const GaussianProcess& gp = search.gps[g];
  const GpHyperparameters& h = gp.hyperparameters();
  nlohmann::json inputs = {"theta_deg", "alpha_deg"};
  if (search.uses_distance) inputs.push_back("distance_mm");
  std::vector<double> lengths(h.length_scales.data(),
                              h.length_scales.data() + h.length_scales.size());
  return {{"models", search.modelled[g]},
          {"kernel", "matern52"},
          {"inputs", inputs},
          {"length_scales", lengths},
          {"signal_sd", h.signal_sd},
          {"noise_sd", h.noise_sd},
          {"prior_mean", gp.prior_mean()},
          {"log_marginal_likelihood", gp.log_marginal_likelihood()},
          {"directions", gp.data().inputs.rows()}};
}

nlohmann::json surrogate_json(const DirectionSearch& search,
                              const SearchSettings& s) {
  nlohmann::json gps = nlohmann::json::array();
  for (size_t g = 0; g < search.gps.size(); ++g)
    gps.push_back(gp_json(search, g));
  nlohmann::json j = {{"kind", surrogate_key(search.surrogate)}, {"gps", gps}};
  if (search.surrogate == SurrogateKind::kFeatures) {
    j["latent_draws"] = s.latent_draws;
    j["noise_draws"] = s.noise_draws;
  }
  return j;
}

nlohmann::json best_json(const DirectionSearch& search,
                         const DirectionLattice& lattice,
                         const SearchSettings& settings) {
  const BelievedBest& b = search.best;
  nlohmann::json j = command_json(lattice.command(b.cell));
  j["mean"] = b.mean;
  j["sd"] = b.sd;
  j["reward_ci"] = {b.mean - 1.959963984540054 * b.sd,
                    b.mean + 1.959963984540054 * b.sd};
  j["pushes"] = search.cells[b.cell].pushes;
  j["draws"] = settings.best_draws;
  j["seed"] = settings.seed;
  if (b.probability && b.interval) {
    j["probability"] = *b.probability;
    j["theta_ci"] = (*b.interval)[0];
    j["alpha_ci"] = (*b.interval)[1];
    j["distance_ci"] = (*b.interval)[2];
  } else {
    for (const char* key :
         {"probability", "theta_ci", "alpha_ci", "distance_ci"})
      j[key] = nullptr;
  }
  return j;
}

}  // namespace

std::string suggest_csv(const DirectionSearch& search,
                        const DirectionLattice& lattice) {
  CsvWriter w({"rank", "theta_deg", "alpha_deg", "distance_mm", "mean", "sd",
               "acquisition", "pushes"});
  int rank = 0;
  for (const DirectionSuggestion& s : search.suggestions) {
    const Eigen::Vector3d c = lattice.command(s.cell);
    w.cell(++rank).cell(c[0]).cell(c[1]).cell(c[2]);
    w.cell(s.mean).cell(s.sd).cell(s.acquisition);
    w.cell(static_cast<long long>(search.cells[s.cell].pushes));
    w.end_row();
  }
  return w.text();
}

std::string surrogate_csv(const DirectionSearch& search,
                          const DirectionLattice& lattice,
                          const SuggestContext& context) {
  const auto observed = observed_means(context.observations, lattice);
  CsvWriter w({"theta_deg", "alpha_deg", "distance_mm", "pushes",
               "observed_mean", "mean", "sd", "acquisition"});
  for (size_t c = 0; c < lattice.size(); ++c) {
    const Eigen::Vector3d x = lattice.command(c);
    const CellEstimate& e = search.cells[c];
    w.cell(x[0]).cell(x[1]).cell(x[2]);
    w.cell(static_cast<long long>(e.pushes)).cell(observed[c]);
    w.cell(e.mean).cell(e.sd).cell(e.acquisition);
    w.end_row();
  }
  return w.text();
}

std::string suggest_json(const DirectionSearch& search,
                         const DirectionLattice& lattice,
                         const SuggestContext& context) {
  const RewardNames& names = reward_names(context.reward);
  nlohmann::json j;
  j["session"] = context.session;
  j["reward"] = {{"kind", names.key}, {"symbol", names.symbol}};
  j["settings"] = reward_settings_json(context.settings);
  j["pushes"] = {{"total", context.pushes},
                 {"used", context.used},
                 {"left_out", context.pushes - context.used},
                 {"directions", search.gps.front().data().inputs.rows()}};
  j["lattice"] = {
      {"theta_deg", axis_json(context.axes[0], context.sources[0])},
      {"alpha_deg", axis_json(context.axes[1], context.sources[1])},
      {"distance_mm", axis_json(context.axes[2], context.sources[2])},
      {"cells", lattice.size()}};
  const SearchSettings& s = context.search;
  j["surrogate"] = surrogate_json(search, s);
  nlohmann::json acquisition = {{"rule", acquisition_key(s.rule)},
                                {"incumbent", search.incumbent},
                                {"batch", s.batch}};
  if (s.rule == AcquisitionRule::kUpperConfidenceBound) {
    acquisition["kappa"] = s.kappa;
  } else {
    acquisition["xi"] = s.xi;
  }
  j["acquisition"] = acquisition;
  nlohmann::json suggestions = nlohmann::json::array();
  int rank = 0;
  for (const DirectionSuggestion& g : search.suggestions) {
    nlohmann::json e = command_json(lattice.command(g.cell));
    e["rank"] = ++rank;
    e["mean"] = g.mean;
    e["sd"] = g.sd;
    e["acquisition"] = g.acquisition;
    e["pushes"] = search.cells[g.cell].pushes;
    suggestions.push_back(e);
  }
  j["suggestions"] = suggestions;
  j["best"] = best_json(search, lattice, s);
  return j.dump(2) + "\n";
}

}  // namespace pushlab
