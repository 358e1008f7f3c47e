#pragma once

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

}  // namespace pushlab
