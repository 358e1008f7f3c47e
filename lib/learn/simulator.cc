#include "pushlab/learn/simulator.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "pushlab/io/input_error.h"
#include "pushlab/rewards/push_rewards.h"
#include "pushlab/stats/rng.h"

namespace pushlab {

const char* network_name(int network) {
  static const char* names[] = {"visual", "pk1", "pk2", "pk4"};
  return names[network];
}

const char* network_units(int network) {
  static const char* units[] = {"rad", "counts/s", "counts/s", "counts"};
  return units[network];
}

SimulatorOutputs Simulator::evaluate(double theta_deg, double alpha_deg,
                                     double distance_mm) const {
  const Eigen::Vector3d z = standardise(theta_deg, alpha_deg, distance_mm);
  return {evaluate(kVisualNet, z), evaluate(kPk1Net, z), evaluate(kPk2Net, z),
          evaluate(kPk4Net, z)};
}

std::optional<double> network_target(const PushRow& push, int network,
                                     const RewardSettings& rewards) {
  switch (network) {
    case kVisualNet:
      if (!push.vr) return std::nullopt;
      return visual_reward(*push.vr, rewards);
    case kPk1Net:
      return push.pk1;
    case kPk2Net:
      return push.pk2;
    default:
      return push.pk4;
  }
}

namespace {

Eigen::MatrixXd standardised(const Simulator& sim, const Eigen::MatrixXd& x) {
  Eigen::MatrixXd z(x.rows(), 3);
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    z.row(i) = sim.standardise(x(i, 0), x(i, 1), x(i, 2)).transpose();
  return z;
}

Eigen::MatrixXd rows_of(const Eigen::MatrixXd& m, const std::vector<long>& r) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(r.size()), m.cols());
  for (size_t i = 0; i < r.size(); ++i) out.row(i) = m.row(r[i]);
  return out;
}

Eigen::VectorXd rows_of(const Eigen::VectorXd& v, const std::vector<long>& r) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(r.size()));
  for (size_t i = 0; i < r.size(); ++i) out[i] = v[r[i]];
  return out;
}

}  // namespace

SimulatorTraining train_simulator(const PushTable& table,
                                  const SimulatorTrainOptions& options) {
  SimulatorTraining t;
  Simulator& sim = t.simulator;
  RewardOverrides given;
  given.manipulation = options.manipulation;
  given.axis = options.axis;
  sim.rewards = resolve_reward_settings(given);

  // Algorithm 1 order: P_l, theta, alpha (stable: repeats keep file order).
  std::vector<const PushRow*> rows;
  for (const PushRow& p : table.rows) rows.push_back(&p);
  std::stable_sort(rows.begin(), rows.end(),
                   [](const PushRow* a, const PushRow* b) {
                     if (a->distance_mm != b->distance_mm)
                       return a->distance_mm < b->distance_mm;
                     if (a->theta_deg != b->theta_deg)
                       return a->theta_deg < b->theta_deg;
                     return a->alpha_deg < b->alpha_deg;
                   });
  if (rows.size() < 2)
    throw_in_file(table.file, "need at least 2 pushes to train a simulator");

  // Standardisation over every commanded push; a constant input keeps sd 1.
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const PushRow* p : rows)
    sum += Eigen::Vector3d(p->theta_deg, p->alpha_deg, p->distance_mm);
  sim.input_mean = sum / static_cast<double>(rows.size());
  Eigen::Vector3d ss = Eigen::Vector3d::Zero();
  for (const PushRow* p : rows) {
    const Eigen::Vector3d d =
        Eigen::Vector3d(p->theta_deg, p->alpha_deg, p->distance_mm) -
        sim.input_mean;
    ss += d.cwiseProduct(d);
  }
  for (int j = 0; j < 3; ++j) {
    const double sd = std::sqrt(ss[j] / static_cast<double>(rows.size() - 1));
    sim.input_sd[j] = sd > 1e-12 ? sd : 1.0;
  }

  for (int net = 0; net < kSimulatorNetworks; ++net) {
    std::vector<std::array<double, 4>> samples;  // theta, alpha, P_l, target
    std::vector<long> lines;
    for (const PushRow* p : rows) {
      const std::optional<double> y = network_target(*p, net, sim.rewards);
      if (!y) continue;
      samples.push_back({p->theta_deg, p->alpha_deg, p->distance_mm, *y});
      lines.push_back(p->line);
    }
    const std::string absent = absent_columns_text(
        table, net == kVisualNet
                   ? std::vector<std::string>{"vr_x", "vr_y", "vr_z"}
                   : std::vector<std::string>{network_name(net)});
    if (!absent.empty()) {
      throw_in_file(
          table.file,
          fmt::format(
              "the {} network needs {}: {}", network_name(net),
              net == kVisualNet ? "vr_x, vr_y, vr_z" : network_name(net),
              absent));
    }
    if (samples.size() < 2) {
      throw_in_file(
          table.file,
          fmt::format("only {} push{} with {}: the {} network needs "
                      "at least 2",
                      samples.size(), samples.size() == 1 ? "" : "es",
                      net == kVisualNet ? "vr_x,vr_y,vr_z" : network_name(net),
                      network_name(net)));
    }
    NetworkData& data = t.data[net];
    const auto n = static_cast<Eigen::Index>(samples.size());
    data.inputs.resize(n, 3);
    data.targets.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      for (int j = 0; j < 3; ++j) data.inputs(i, j) = samples[i][j];
      data.targets[i] = samples[i][3];
    }
    data.lines = lines;

    const int kernels =
        net == kVisualNet ? options.visual_kernels : options.haptic_kernels;
    const uint64_t seed = run_seed(options.seed, static_cast<uint64_t>(net));
    const Eigen::MatrixXd z = standardised(sim, data.inputs);
    sim.networks[net] =
        train_rbfn(z, data.targets, kernels, options.sigma, seed);
    NetworkReport& rep = t.reports[net];
    rep.kernels = static_cast<int>(sim.networks[net].kernels());
    rep.n = n;
    rep.mse = rbfn_mse(sim.networks[net], z, data.targets);

    // Held-out check: a seeded shuffle, the first fraction held out.
    std::vector<long> order(static_cast<size_t>(n));
    std::iota(order.begin(), order.end(), 0L);
    Rng rng(run_seed(options.seed, 100 + static_cast<uint64_t>(net)));
    for (size_t i = order.size() - 1; i > 0; --i)
      std::swap(order[i], order[rng.below(i + 1)]);
    const auto held = static_cast<size_t>(
        std::llround(options.holdout_fraction * static_cast<double>(n)));
    if (held >= 1 && held + 2 <= order.size()) {
      std::vector<long> test(order.begin(), order.begin() + held);
      std::vector<long> fit(order.begin() + held, order.end());
      std::sort(test.begin(), test.end());
      std::sort(fit.begin(), fit.end());
      const Rbfn check = train_rbfn(rows_of(z, fit), rows_of(data.targets, fit),
                                    kernels, options.sigma, seed);
      rep.n_fit = static_cast<long>(fit.size());
      rep.n_heldout = static_cast<long>(test.size());
      rep.mse_fit =
          rbfn_mse(check, rows_of(z, fit), rows_of(data.targets, fit));
      rep.mse_heldout =
          rbfn_mse(check, rows_of(z, test), rows_of(data.targets, test));
    }
    if (net == kPk4Net) {
      sim.pk4_mean = data.targets.mean();
      sim.pk4_sd =
          std::sqrt((data.targets.array() - sim.pk4_mean).square().sum() /
                    static_cast<double>(n - 1));
    }
  }
  return t;
}

}  // namespace pushlab
