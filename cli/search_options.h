#pragma once

// The Bayesian search's options (--surrogate, --acquisition, --xi, --kappa)
// of suggest and explore: one spelling, one check (docs/methods.md 10).

#include <CLI/CLI.hpp>
#include <string>

#include "pushlab/rewards/direction_search.h"

namespace pushlab {

struct SearchCliOptions {
  std::string acquisition = "aei";
  std::string surrogate = "features";
  double xi = 0, kappa = 2;
};

// Adds the options; `surrogate_help` says what --surrogate chooses for
// the command.
void add_search_options(CLI::App& sub, SearchCliOptions& options,
                        const std::string& surrogate_help);

// The options into a search's settings (rule, surrogate, xi, kappa).
void apply_search_options(const SearchCliOptions& options,
                          SearchSettings& settings);

}  // namespace pushlab
