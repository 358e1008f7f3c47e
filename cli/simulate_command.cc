// pushlab simulate train PUSHES.csv -o OUT: the RBFN manipulation simulator
// of section 5.2 (docs/methods.md 6) -> simulator.json, rbfn_mse.csv, figures.
// pushlab simulate eval SIMULATOR.json THETA ALPHA P_L: its four outputs.

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>

#include "command.h"
#include "pushlab/io/csv_writer.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/output_dir.h"
#include "pushlab/io/provenance.h"
#include "pushlab/io/push_table_reader.h"
#include "pushlab/learn/simulator_json.h"
#include "simulate.h"
#include "usage_error.h"
#include "vector_option.h"

namespace pushlab {
namespace {

struct TrainArgs {
  std::string pushes, out, manipulation = "yaw", axis;
  int visual_kernels = 45, haptic_kernels = 50;
  double sigma = 1, holdout = 0.2;
  long long seed = 1;
  CommonOptions common;
};

struct EvalArgs {
  std::string simulator;
  double theta = 0, alpha = 0, distance = 0;
  CommonOptions common;
};

int run_train(const TrainArgs& a) {
  Provenance provenance("simulate train", command_line());
  const PushTable table = read_push_table(a.pushes);
  if (table.rows.empty())
    throw_in_file(a.pushes, "no pushes: the table has only a header");
  SimulatorTrainOptions o;
  o.visual_kernels = a.visual_kernels;
  o.haptic_kernels = a.haptic_kernels;
  o.sigma = a.sigma;
  o.seed = static_cast<uint64_t>(a.seed);
  o.holdout_fraction = a.holdout;
  o.manipulation = a.manipulation;
  o.axis = parse_vec3(a.axis, "--axis");
  const SimulatorTraining t = train_simulator(table, o);
  const std::string session = table_session_name(table);

  nlohmann::json training{{"pushes", table.rows.size()},
                          {"session", session},
                          {"seed", a.seed},
                          {"visual_kernels", a.visual_kernels},
                          {"haptic_kernels", a.haptic_kernels},
                          {"sigma", a.sigma},
                          {"holdout_fraction", a.holdout}};
  nlohmann::json mse = nlohmann::json::object();
  for (int n = 0; n < kSimulatorNetworks; ++n) {
    mse[network_name(n)] = {{"n", t.reports[n].n}, {"mse", t.reports[n].mse}};
  }
  training["mse"] = mse;

  provenance.add_input(a.pushes);
  provenance.set_option("manipulation", a.manipulation);
  provenance.set_option("axis", t.simulator.rewards.axis);
  provenance.set_option("visual_kernels", a.visual_kernels);
  provenance.set_option("haptic_kernels", a.haptic_kernels);
  provenance.set_option("sigma", a.sigma);
  provenance.set_option("holdout", a.holdout);
  provenance.set_option("seed", a.seed);

  OutputDir out(a.out);
  out.write_text("simulator.json",
                 simulator_json(t.simulator, training.dump()));
  out.write_text("rbfn_mse.csv", rbfn_mse_csv(t));
  for (int n = 0; n < kSimulatorNetworks; ++n) {
    plot_network_slices(
        out.path(fmt::format("{}_slices.png", network_name(n))).string(), t, n,
        session);
  }
  plot_visual_cartesian(out.path("visual_cartesian.png").string(), t, session);
  plot_network_sequence(out.path("sequence.png").string(), t, session);
  plot_pk4_distribution(out.path("pk4_distribution.png").string(), t, session);
  out.write_text("provenance.json", provenance.dump());
  out.commit();
  if (!a.common.quiet) {
    fmt::print("simulator from {} pushes ({}) -> {}\n", table.rows.size(),
               session, out.dir().string());
    for (int n = 0; n < kSimulatorNetworks; ++n) {
      const NetworkReport& r = t.reports[n];
      fmt::print(
          "  {:<6} {} kernels, n = {}: MSE {:.4g} ({})^2; held-out {:.4g} "
          "({} pushes, fit on {}: {:.4g})\n",
          network_name(n), r.kernels, r.n, r.mse, network_units(n),
          r.mse_heldout, r.n_heldout, r.n_fit, r.mse_fit);
    }
  }
  return 0;
}

int run_eval(const EvalArgs& a) {
  if (!std::isfinite(a.theta) || !std::isfinite(a.alpha) ||
      !std::isfinite(a.distance))
    throw UsageError("theta, alpha and P_l must be finite numbers");
  const Simulator sim = read_simulator(a.simulator);
  const SimulatorOutputs o = sim.evaluate(a.theta, a.alpha, a.distance);
  fmt::print("r_v,pk1,pk2,pk4\n{},{},{},{}\n", format_number(o.r_v),
             format_number(o.pk1), format_number(o.pk2), format_number(o.pk4));
  return 0;
}

}  // namespace

std::function<int()> setup_simulate_command(CLI::App& sub) {
  sub.require_subcommand(1);
  auto t = std::make_shared<TrainArgs>();
  CLI::App* train =
      sub.add_subcommand("train", "Fit the RBFN simulator to a pushes.csv");
  train
      ->add_option("pushes", t->pushes,
                   "pushes.csv of a density push experiment")
      ->required();
  train->add_option("-o,--out", t->out, "Output directory")->required();
  train
      ->add_option("--manipulation", t->manipulation,
                   "yaw or pitch: the expected axis V_r' of the visual "
                   "reward (docs/methods.md 2); the density experiment is yaw")
      ->check(CLI::IsMember({"yaw", "pitch"}));
  train->add_option("--axis", t->axis,
                    "Expected rotation axis V_r' = x,y,z of the visual "
                    "reward (normalised); default: the manipulation's (a "
                    "session's expected_axis belongs here)");
  train
      ->add_option("--visual-kernels", t->visual_kernels,
                   "Kernels of the visual network")
      ->check(CLI::Range(1, 100000));
  train
      ->add_option("--haptic-kernels", t->haptic_kernels,
                   "Kernels of each haptic network")
      ->check(CLI::Range(1, 100000));
  train->add_option("--sigma", t->sigma, "Kernel width on standardised inputs")
      ->check(CLI::Range(1e-6, 1e6));
  train
      ->add_option("--holdout", t->holdout,
                   "Fraction of pushes held out for the check fit")
      ->check(CLI::Range(0.0, 0.9));
  train->add_option("--seed", t->seed, "Seed of k-means and the hold-out");
  add_common_options(*train, t->common);

  auto e = std::make_shared<EvalArgs>();
  CLI::App* eval = sub.add_subcommand(
      "eval", "Print the simulator's outputs for one push command");
  eval->add_option("simulator", e->simulator, "simulator.json")->required();
  eval->add_option("theta", e->theta, "theta (deg)")->required();
  eval->add_option("alpha", e->alpha, "alpha (deg)")->required();
  eval->add_option("distance", e->distance, "P_l (mm)")->required();
  add_common_options(*eval, e->common);
  return
      [train, t, e] { return train->parsed() ? run_train(*t) : run_eval(*e); };
}

}  // namespace pushlab
