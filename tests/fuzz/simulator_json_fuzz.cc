// simulator.json of `simulate`, `learn` and `explore`
// (lib/learn/simulator_json.cc), and one evaluation of what it accepts.
#include "fuzz_target.h"
#include "pushlab/learn/simulator_json.h"

PUSHLAB_FUZZ_TARGET(simulator_json) {
  const std::string path =
      pushlab::fuzz::write_fuzz_file("simulator.json", bytes);
  const pushlab::Simulator sim = pushlab::read_simulator(path);
  sim.evaluate(10, 20, 30);
  pushlab::read_simulator_residual_sd(path);
}
