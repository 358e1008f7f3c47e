#include "search_options.h"

namespace pushlab {

void add_search_options(CLI::App& sub, SearchCliOptions& options,
                        const std::string& surrogate_help) {
  sub.add_option("--surrogate", options.surrogate, surrogate_help)
      ->capture_default_str()
      ->check(CLI::IsMember({"features", "reward"}));
  sub.add_option("--acquisition", options.acquisition,
                 "aei (augmented expected improvement, for noisy pushes), ei "
                 "(expected improvement) or ucb (upper confidence bound)")
      ->capture_default_str()
      ->check(CLI::IsMember({"aei", "ei", "ucb"}));
  sub.add_option("--xi", options.xi,
                 "EI's margin over the incumbent (reward units)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--kappa", options.kappa, "UCB's multiple of the posterior sd")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
}

void apply_search_options(const SearchCliOptions& options,
                          SearchSettings& settings) {
  // CLI has checked the keys.
  settings.rule = *acquisition_rule(options.acquisition);
  settings.surrogate = *surrogate_kind(options.surrogate);
  settings.xi = options.xi;
  settings.kappa = options.kappa;
}

}  // namespace pushlab
