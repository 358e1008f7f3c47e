#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pushlab/io/push_table_reader.h"
#include "pushlab/learn/rbfn.h"
#include "pushlab/rewards/reward_settings.h"

namespace pushlab {

// The four networks of the manipulation simulator (section 5.2.3).
enum SimulatorNetwork { kVisualNet = 0, kPk1Net = 1, kPk2Net = 2, kPk4Net = 3 };
constexpr int kSimulatorNetworks = 4;
// "visual", "pk1", "pk2", "pk4".
const char* network_name(int network);
// Units of a network's output: "rad", "counts/s", "counts/s", "counts".
const char* network_units(int network);

struct SimulatorOutputs {
  double r_v = 0, pk1 = 0, pk2 = 0, pk4 = 0;
};

// The RBFN simulator: (theta, alpha, P_l) of a push command (deg, deg, mm)
// to the visual reward R_V (Eq. 4.3, rad) and the haptic features pk1, pk2,
// pk4. Inputs are standardised (z = (x - mean) / sd) before the kernels.
struct Simulator {
  Eigen::Vector3d input_mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d input_sd = Eigen::Vector3d::Ones();
  std::array<Rbfn, kSimulatorNetworks> networks;
  RewardSettings rewards;  // the manipulation the visual target is for
  // The measured pk4 distribution (Fig. 5.10(b)); the thesis does not use
  // the pk4 network for learning.
  double pk4_mean = 0, pk4_sd = 0;

  Eigen::Vector3d standardise(double theta_deg, double alpha_deg,
                              double distance_mm) const {
    return (Eigen::Vector3d(theta_deg, alpha_deg, distance_mm) - input_mean)
        .cwiseQuotient(input_sd);
  }
  double evaluate(int network, const Eigen::Vector3d& z) const {
    return networks[network].evaluate(z);
  }
  SimulatorOutputs evaluate(double theta_deg, double alpha_deg,
                            double distance_mm) const;
};

// What network `network` is trained to give for a push: R_V = V_r . V_r'
// (with `rewards`' axis), pk1, pk2 or pk4; none when the push lacks it.
std::optional<double> network_target(const PushRow& push, int network,
                                     const RewardSettings& rewards);

struct SimulatorTrainOptions {
  int visual_kernels = 45;  // docs/methods.md 6
  int haptic_kernels = 50;
  double sigma = 1;
  uint64_t seed = 1;
  double holdout_fraction = 0.2;  // of each network's pushes, for rbfn_mse.csv
  std::string manipulation = "yaw";
  // V_r' of the visual reward (normalised); unset: the manipulation's.
  std::optional<Vec3> axis;
};

// One network's training set (pushes with its target present), in the
// order of Algorithm 1 (P_l, then theta, then alpha).
struct NetworkData {
  Eigen::MatrixXd inputs;  // n x 3: theta_deg, alpha_deg, distance_mm
  Eigen::VectorXd targets;
  std::vector<long> lines;  // line of each push in the table
};

struct NetworkReport {
  int kernels = 0;
  long n = 0;
  double mse = 0;  // the simulator's network on all its n pushes
  long n_fit = 0, n_heldout = 0;
  // A second network trained on n_fit pushes, tested on the n_heldout others.
  double mse_fit = 0, mse_heldout = 0;
};

struct SimulatorTraining {
  Simulator simulator;
  std::array<NetworkData, kSimulatorNetworks> data;
  std::array<NetworkReport, kSimulatorNetworks> reports;
};

// Trains the four networks (docs/methods.md 6) on a pushes.csv. Throws
// InputError naming the file when a network has fewer than 2 pushes.
SimulatorTraining train_simulator(const PushTable& table,
                                  const SimulatorTrainOptions& options);

}  // namespace pushlab
