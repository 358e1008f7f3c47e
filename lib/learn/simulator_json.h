#pragma once

#include <array>
#include <string>

#include "pushlab/learn/simulator.h"

namespace pushlab {

// simulator.json: everything needed to evaluate the simulator (input
// standardisation, per network its centres in standardised units, width and
// output weights), the reward settings of its visual target and the pk4
// distribution. `extra` (a JSON object's text, may be empty) is added under
// "training".
std::string simulator_json(const Simulator& simulator,
                           const std::string& training_json = "");

// Reads a simulator.json; throws InputError naming the file and the key
// for bad JSON, a missing key or a value of the wrong kind or size.
Simulator read_simulator(const std::string& path);
Simulator parse_simulator(const std::string& text, const std::string& file);

// The push-to-push variation the networks do not explain: per network
// (visual, pk1, pk2, pk4) sqrt of training.mse.<network>.mse, the mean
// squared residual on the training pushes that simulate train writes.
// Throws InputError naming the file and the key when one is missing.
std::array<double, kSimulatorNetworks> read_simulator_residual_sd(
    const std::string& path);

}  // namespace pushlab
