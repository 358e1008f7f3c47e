// pushlab learn SIMULATOR.json -o OUT: push paths learned in the RBFN
// simulator by episodic REINFORCE (Algorithm 2, Table 5.1) and/or episodic
// natural actor-critic (Algorithm 3, Table 5.2) with the episode reward of
// Eq. 5.36 for visual-only (k = [1, 0]) and/or visual-haptic (k = [1, k_H])
// rewards (docs/methods.md 6), --runs independent runs per combination.
//
// Run i of every combination uses the seed of (--seed, i): the same initial
// policy and random stream for visual and visual-haptic rewards (a paired
// comparison), and results do not depend on -j.

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <memory>

#include "command.h"
#include "learn.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/output_dir.h"
#include "pushlab/io/progress.h"
#include "pushlab/io/provenance.h"
#include "pushlab/learn/enac.h"
#include "pushlab/learn/simulator_json.h"
#include "pushlab/stats/rng.h"
#include "pushlab/stats/student_t.h"
#include "usage_error.h"

namespace pushlab {
namespace {

struct LearnArgs {
  std::string simulator, out;
  std::vector<std::string> algos{"reinforce"}, rewards{"visual"};
  int runs = 20;
  std::optional<int> episodes;
  int rollouts = 50;
  double k_haptic = 0.01;
  bool enac_plain_step = false;
  std::string haptic_reward = "distance";
  long long seed = 1;
  CommonOptions common;
};

// Each name once, in the order given; "a,b" and repeated options both work.
std::vector<std::string> unique_list(const std::vector<std::string>& given) {
  std::vector<std::string> out;
  for (const std::string& g : given)
    if (std::find(out.begin(), out.end(), g) == out.end()) out.push_back(g);
  return out;
}

void print_cell(const LearnCell& cell) {
  for (const char* measure : {"reward", "visual"}) {
    const auto& res = std::string(measure) == "reward" ? cell.reward_plateau
                                                       : cell.visual_plateau;
    const EpisodesSummary s = summarize_episodes(res);
    double plateau = 0, initial = 0;
    for (const PlateauResult& p : res)
      plateau += p.plateau, initial += p.initial;
    plateau /= static_cast<double>(res.size());
    initial /= static_cast<double>(res.size());
    fmt::print(
        "  {:<9} {:<13} {:<6}: {:.3f} -> plateau {:.3f}; episodes to 95 %: "
        "{}{} ({} of {} runs)\n",
        cell.algo, cell.rewards, measure, initial, plateau,
        s.n ? fmt::format("{:.0f}", s.mean) : "-",
        s.has_interval
            ? fmt::format(" [95 % CI {:.0f}, {:.0f}]", s.ci_low, s.ci_high)
            : "",
        s.n, res.size());
  }
}

// Paired visual-haptic minus visual-only episodes to plateau, per run.
void print_comparison(const std::vector<LearnCell>& cells) {
  for (const LearnCell& vh : cells) {
    if (vh.rewards != "visual-haptic") continue;
    for (const LearnCell& v : cells) {
      if (v.rewards != "visual" || v.algo != vh.algo) continue;
      for (const char* measure : {"reward", "visual"}) {
        const bool own = std::string(measure) == "reward";
        const auto& a = own ? vh.reward_plateau : vh.visual_plateau;
        const auto& b = own ? v.reward_plateau : v.visual_plateau;
        std::vector<double> d;
        for (size_t i = 0; i < std::min(a.size(), b.size()); ++i)
          if (a[i].episodes && b[i].episodes)
            d.push_back(static_cast<double>(*a[i].episodes - *b[i].episodes));
        if (d.size() < 2) continue;
        double mean = 0, ss = 0;
        for (double x : d) mean += x;
        mean /= static_cast<double>(d.size());
        for (double x : d) ss += (x - mean) * (x - mean);
        const double se = std::sqrt(ss / static_cast<double>(d.size() - 1) /
                                    static_cast<double>(d.size()));
        const double h =
            student_t_quantile(0.975, static_cast<double>(d.size() - 1)) * se;
        fmt::print(
            "  {} {}: visual-haptic - visual episodes to plateau = {:.1f} "
            "[95 % CI {:.1f}, {:.1f}] over {} paired runs\n",
            vh.algo, measure, mean, mean - h, mean + h, d.size());
      }
    }
  }
}

// One cell per (algorithm, rewards) with its environment, in that order.
void make_cells(const LearnArgs& args, const Simulator& sim,
                const std::vector<std::string>& algos,
                const std::vector<std::string>& rewards,
                std::vector<LearnCell>& cells,
                std::vector<PushEnvironment>& envs) {
  for (const std::string& algo : algos)
    for (const std::string& r : rewards) {
      LearnCell c;
      c.algo = algo;
      c.rewards = r;
      c.runs.resize(static_cast<size_t>(args.runs));
      cells.push_back(std::move(c));
      EpisodeSettings e;
      e.k_haptic = r == "visual-haptic" ? args.k_haptic : 0.0;
      e.haptic_force = args.haptic_reward == "force";
      envs.emplace_back(sim, e);
    }
}

// Every run of every cell, in parallel; run r of every cell uses the same
// seed.
void run_cells(const LearnArgs& args, const std::vector<PushEnvironment>& envs,
               const ReinforceSettings& rs, const EnacSettings& es,
               std::vector<LearnCell>& cells) {
  const size_t total = cells.size() * static_cast<size_t>(args.runs);
  Progress progress("learn", static_cast<long>(total), !args.common.quiet);
  std::atomic<long> done{0};
  tbb::task_arena arena(resolved_jobs(args.common));
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, total, 1),
        [&](const tbb::blocked_range<size_t>& range) {
          for (size_t t = range.begin(); t != range.end(); ++t) {
            const size_t c = t / static_cast<size_t>(args.runs);
            const size_t r = t % static_cast<size_t>(args.runs);
            const uint64_t seed = run_seed(static_cast<uint64_t>(args.seed), r);
            cells[c].runs[r] = cells[c].algo == "enac"
                                   ? run_enac(envs[c], es, seed)
                                   : run_reinforce(envs[c], rs, seed);
            ++done;
          }
        });
  });
  progress.update(done);
  progress.finish();

  for (LearnCell& c : cells) {
    for (const LearningRun& run : c.runs) {
      c.reward_plateau.push_back(episodes_to_plateau(run.reward));
      c.visual_plateau.push_back(episodes_to_plateau(run.visual));
    }
  }
}

void record_settings(const LearnArgs& args,
                     const std::vector<std::string>& algos,
                     const std::vector<std::string>& rewards,
                     const ReinforceSettings& rs, const EnacSettings& es,
                     Provenance& provenance) {
  provenance.add_input(args.simulator);
  provenance.set_option("algo", algos);
  provenance.set_option("rewards", rewards);
  provenance.set_option("runs", args.runs);
  provenance.set_option("reinforce", {{"episodes", rs.episodes},
                                      {"sigma", rs.sigma},
                                      {"learning_rate", rs.learning_rate},
                                      {"hidden", PolicyNetwork::kHidden},
                                      {"init_range", rs.init_range}});
  provenance.set_option("enac",
                        {{"episodes", es.episodes},
                         {"sigma", es.sigma},
                         {"learning_rate", es.learning_rate},
                         {"rollouts", es.rollouts},
                         {"step", es.fisher_step ? "fisher" : "plain"}});
  const EpisodeSettings e0;
  provenance.set_option("episode", {{"horizon", e0.horizon},
                                    {"gamma", e0.gamma},
                                    {"step_mm", e0.step_mm},
                                    {"k_haptic", args.k_haptic},
                                    {"haptic_reward", args.haptic_reward},
                                    {"final_weight", e0.final_weight},
                                    {"start_sd_mm", e0.start_sd_mm}});
  const PlateauSettings ps;
  provenance.set_option("plateau", {{"smooth_fraction", ps.smooth_fraction},
                                    {"tail_fraction", ps.tail_fraction},
                                    {"level", ps.level}});
  provenance.set_option("seed", args.seed);
}

// The tables and figures; provenance.json last, then the directory is
// committed.
void write_outputs(const LearnArgs& args, const Simulator& sim,
                   const std::vector<LearnCell>& cells,
                   const Provenance& provenance, OutputDir& out) {
  out.write_text("curves.csv", curves_csv(cells));
  out.write_text("paths.csv", paths_csv(cells));
  out.write_text("summary.csv", summary_csv(cells));
  const std::string context =
      fmt::format("{} runs, seed {}; simulator {} ({} manipulation)", args.runs,
                  args.seed, args.simulator, sim.rewards.manipulation);
  for (const LearnCell& c : cells) {
    const std::string stem = c.algo + "_" + c.rewards;
    plot_learning_curves(out.path("curves_" + stem + ".png").string(), c,
                         context);
    plot_traces(out.path("traces_" + stem + ".png").string(), c, context);
    plot_paths(out.path("paths_" + stem + ".png").string(), c, context);
  }
  plot_learning_speed(out.path("learning_speed.png").string(), cells, context);
  out.write_text("provenance.json", provenance.dump());
  out.commit();
}

int run_learn(const LearnArgs& args) {
  Provenance provenance("learn", command_line());
  const Simulator sim = read_simulator(args.simulator);
  const auto algos = unique_list(args.algos);
  const auto rewards = unique_list(args.rewards);

  std::vector<LearnCell> cells;
  std::vector<PushEnvironment> envs;
  make_cells(args, sim, algos, rewards, cells, envs);
  ReinforceSettings rs;
  EnacSettings es;
  es.rollouts = args.rollouts;
  es.fisher_step = !args.enac_plain_step;
  if (args.episodes) rs.episodes = es.episodes = *args.episodes;
  // Every episode of every run is kept for curves.csv (4 numbers each).
  const double kept = static_cast<double>(cells.size()) * args.runs *
                      std::max(rs.episodes, es.episodes);
  if (kept > 2e8) {
    throw UsageError(fmt::format(
        "--runs {} x {} episodes x {} combinations: more than 2e8 episodes "
        "to keep; use fewer runs or episodes",
        args.runs, std::max(rs.episodes, es.episodes), cells.size()));
  }

  run_cells(args, envs, rs, es, cells);
  record_settings(args, algos, rewards, rs, es, provenance);
  OutputDir out(args.out);
  write_outputs(args, sim, cells, provenance, out);
  if (!args.common.quiet) {
    fmt::print("{} combination{} x {} runs -> {}\n", cells.size(),
               cells.size() == 1 ? "" : "s", args.runs, out.dir().string());
    for (const LearnCell& c : cells) print_cell(c);
    print_comparison(cells);
  }
  return 0;
}

}  // namespace

std::function<int()> setup_learn_command(CLI::App& sub) {
  auto a = std::make_shared<LearnArgs>();
  sub.add_option("simulator", a->simulator,
                 "simulator.json of pushlab simulate train")
      ->required();
  sub.add_option("-o,--out", a->out, "Output directory")->required();
  sub.add_option("--algo", a->algos,
                 "reinforce and/or enac (a list: --algo reinforce,enac)")
      ->delimiter(',')
      ->check(CLI::IsMember({"reinforce", "enac"}));
  sub.add_option("--rewards", a->rewards,
                 "visual and/or visual-haptic (a list)")
      ->delimiter(',')
      ->check(CLI::IsMember({"visual", "visual-haptic"}));
  sub.add_option("--runs", a->runs, "Independent runs per combination")
      ->check(CLI::Range(1, 100000));
  sub.add_option("--episodes", a->episodes,
                 "Episodes per run (default: 2000 REINFORCE, 1000 eNAC)")
      ->check(CLI::Range(1, 10000000));
  sub.add_option("--rollouts", a->rollouts, "eNAC episodes per update")
      ->check(CLI::Range(2, 100000));
  sub.add_option("--k-haptic", a->k_haptic,
                 "Haptic weight of k = [1, k_H] for visual-haptic rewards")
      ->check(CLI::Range(-1e6, 1e6));
  sub.add_option("--haptic-reward", a->haptic_reward,
                 "r_stepH: distance (R_H of Eq. 4.2, pk4 at pK'_3) or force "
                 "(pk1, the push force)")
      ->check(CLI::IsMember({"distance", "force"}));
  sub.add_flag("--enac-plain-step", a->enac_plain_step,
               "eNAC: theta += alpha w (Eq. 5.28) instead of a step of "
               "size alpha in the Fisher metric");
  sub.add_option("--seed", a->seed, "Seed; run i uses (seed, i)");
  add_common_options(sub, a->common);
  return [a] { return run_learn(*a); };
}

}  // namespace pushlab
