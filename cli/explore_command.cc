// pushlab explore SIMULATOR.json -o OUT: exploration campaigns on the RBFN
// simulator for the exhaustive grid, a random order and the GP searches on
// R_total and on R_H alone; how many pushes each needs to find the best
// direction (thesis sections 6.2, 6.3; docs/methods.md 10, docs/cli.md).

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <filesystem>
#include <memory>
#include <mutex>

#include "command.h"
#include "explore.h"
#include "lattice_option.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/output_dir.h"
#include "pushlab/io/progress.h"
#include "pushlab/io/provenance.h"
#include "pushlab/io/push_table_reader.h"
#include "pushlab/learn/simulator_json.h"
#include "reward_options.h"
#include "search_options.h"
#include "usage_error.h"

namespace pushlab {
namespace {

struct ExploreArgs {
  std::string simulator, out;
  std::vector<std::string> pushes;  // the training pushes, for the noise
  RewardOptions rewards;
  std::string theta = "-60,60,15", alpha = "-60,30,15", distance;
  std::vector<std::string> strategies{"grid", "random", "suggest",
                                      "suggest-haptic"};
  int runs = 50, budget = 0, initial = 5;
  double noise = 1;
  SearchCliOptions search;
  uint64_t seed = 1;
  CommonOptions common;
};

ExploreStrategy strategy_of(const std::string& key) {
  for (ExploreStrategy s : kExploreStrategies) {
    if (key == strategy_key(s)) return s;
  }
  throw UsageError("--strategies " + key +
                   ": expected grid, random, suggest or suggest-haptic");
}

// The manipulation's multi-direction P_l (section 4.5): 8 mm yaw, 4 mm pitch.
std::string default_distance(const std::string& manipulation) {
  return manipulation == "pitch" ? "4" : "8";
}

// Reward settings: the options over the simulator's own (its manipulation,
// and always its V_r', which its visual network was trained on).
RewardSettings explore_rewards(const ExploreArgs& a, const Simulator& sim,
                               bool* defaults_only) {
  RewardOptions o = a.rewards;
  if (o.manipulation.empty()) o.manipulation = sim.rewards.manipulation;
  o.axis = fmt::format("{:.17g},{:.17g},{:.17g}", sim.rewards.axis[0],
                       sim.rewards.axis[1], sim.rewards.axis[2]);
  return resolve_reward_options(o, defaults_only);
}

std::vector<StrategyResult> run_strategies(const ExploreArgs& a,
                                           const Simulator& sim,
                                           const ExploreContext& context) {
  std::vector<StrategyResult> results;
  for (const std::string& key : a.strategies) {
    StrategyResult r;
    r.strategy = strategy_of(key);
    r.campaigns.resize(static_cast<size_t>(a.runs));
    results.push_back(std::move(r));
  }
  const size_t runs = static_cast<size_t>(a.runs);
  const size_t total = results.size() * runs;
  Progress progress("explore", static_cast<long>(total), !a.common.quiet);
  std::mutex progress_mutex;
  long done = 0;
  tbb::task_arena arena(resolved_jobs(a.common));
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, total, 1),
        [&](const tbb::blocked_range<size_t>& range) {
          for (size_t t = range.begin(); t != range.end(); ++t) {
            StrategyResult& r = results[t / runs];
            r.campaigns[t % runs] =
                run_campaign(sim, context.settings, context.truth, r.strategy,
                             static_cast<int>(t % runs));
            const std::lock_guard<std::mutex> lock(progress_mutex);
            progress.update(++done);
          }
        });
  });
  progress.finish();
  for (StrategyResult& r : results) {
    std::vector<std::optional<int>> found;
    for (const Campaign& c : r.campaigns) found.push_back(c.found_at);
    r.found = summarise_found(found);
  }
  return results;
}

void print_results(const std::vector<StrategyResult>& results,
                   const ExploreContext& context, const std::string& out) {
  const ExploreSettings& s = context.settings;
  const Eigen::Vector3d best = s.lattice.command(context.truth.best);
  fmt::print(
      "{}: true best ({:g}, {:g}) at P_l = {:g} mm of {} cells; {} "
      "runs of {} pushes -> {}\n",
      context.simulator, best[0], best[1], best[2], s.lattice.size(), s.runs,
      context.budget, out);
  for (const StrategyResult& r : results) {
    const FoundSummary& f = r.found;
    auto text = [](const std::optional<double>& v) {
      return v ? fmt::format("{:g}", *v) : std::string("not found");
    };
    fmt::print(
        "  {:<15} pushes to find: median {} [95 % {}, {}], found in "
        "{} of {} runs\n",
        strategy_key(r.strategy), text(f.median), text(f.ci_low),
        text(f.ci_high), f.found, f.runs);
  }
}

ExploreContext make_context(const ExploreArgs& a, const Simulator& sim) {
  ExploreContext c;
  c.simulator = std::filesystem::path(a.simulator).parent_path().filename();
  if (c.simulator.empty()) c.simulator = a.simulator;
  bool defaults_only = true;
  ExploreSettings& s = c.settings;
  s.rewards = explore_rewards(a, sim, &defaults_only);
  c.settings_text = reward_settings_text(s.rewards, defaults_only);
  const std::string distance = a.distance.empty()
                                   ? default_distance(s.rewards.manipulation)
                                   : a.distance;
  s.lattice = make_lattice(*parse_lattice_axis(a.theta, "--theta"),
                           *parse_lattice_axis(a.alpha, "--alpha"),
                           *parse_lattice_axis(distance, "--distance"));
  require_lattice_size(s.lattice, kMaxSuggestCells);
  s.budget = a.budget;
  c.budget = a.budget > 0 ? a.budget : static_cast<int>(s.lattice.size());
  s.initial = a.initial;
  s.runs = a.runs;
  s.seed = a.seed;
  s.noise = a.noise;
  if (a.noise > 0) {
    if (a.pushes.empty()) {
      s.residual_sd = read_simulator_residual_sd(a.simulator);
      c.noise_source = {"residual", "residual", "residual", "residual"};
    } else {
      std::vector<PushTable> tables;
      for (const std::string& f : a.pushes)
        tables.push_back(read_push_table(f));
      const PushNoise noise = push_noise_at(sim, tables, s.lattice.distances);
      s.residual_sd = noise.sd;
      for (size_t k = 0; k < 4; ++k)
        c.noise_source[k] = noise.from_repeats[k] ? "repeats" : "residual";
    }
  }
  apply_search_options(a.search, s.search);
  c.truth = simulated_truth(sim, s);
  return c;
}

int run_explore(const ExploreArgs& a) {
  Provenance provenance("explore", command_line());
  const Simulator sim = read_simulator(a.simulator);
  const ExploreContext context = make_context(a, sim);
  const std::vector<StrategyResult> results = run_strategies(a, sim, context);

  provenance.add_input(a.simulator);
  for (const std::string& f : a.pushes) provenance.add_input(f);
  set_reward_provenance(provenance, context.settings.rewards);
  provenance.set_option("theta", a.theta);
  provenance.set_option("alpha", a.alpha);
  provenance.set_option("distance", context.settings.lattice.distances);
  provenance.set_option("strategies", a.strategies);
  provenance.set_option("runs", a.runs);
  provenance.set_option("budget", context.budget);
  provenance.set_option("initial", a.initial);
  provenance.set_option("noise", a.noise);
  provenance.set_option("surrogate", a.search.surrogate);
  provenance.set_option("acquisition", a.search.acquisition);
  provenance.set_option("xi", a.search.xi);
  provenance.set_option("kappa", a.search.kappa);
  provenance.set_option("seed", a.seed);
  OutputDir out(a.out);
  out.write_text("summary.csv", summary_csv(results, context));
  out.write_text("campaigns.csv", campaigns_csv(results, context));
  out.write_text("regret.csv", regret_csv(results));
  out.write_text("truth.csv", truth_csv(context));
  out.write_text("explore.json", explore_json(results, context));
  plot_pushes_to_find(out.path("pushes_to_find.png").string(), results,
                      context);
  plot_regret(out.path("regret.png").string(), results, context);
  out.write_text("provenance.json", provenance.dump());
  out.commit();
  if (!a.common.quiet) print_results(results, context, a.out);
  return 0;
}

}  // namespace

std::function<int()> setup_explore_command(CLI::App& sub) {
  auto a = std::make_shared<ExploreArgs>();
  sub.add_option("simulator", a->simulator,
                 "simulator.json of pushlab simulate train")
      ->required();
  sub.add_option("-o,--out", a->out, "Output directory")->required();
  sub.add_option("--pushes", a->pushes,
                 "pushes.csv of the simulator's training experiment (one or "
                 "more sessions): the push noise at the explored P_l, from "
                 "repeated commands or else the networks' residual (default: "
                 "the residual over all training pushes, training.mse)")
      ->delimiter(',');
  add_reward_options(sub, a->rewards, false);
  sub.add_option("--theta", a->theta,
                 "The hand's theta range MIN,MAX,STEP (deg)")
      ->capture_default_str();
  sub.add_option("--alpha", a->alpha,
                 "The hand's alpha range MIN,MAX,STEP (deg)")
      ->capture_default_str();
  sub.add_option("--distance", a->distance,
                 "P_l (mm), or MIN,MAX,STEP; default: the manipulation's "
                 "multi-direction distance (yaw 8, pitch 4)");
  sub.add_option("--strategies", a->strategies,
                 "Strategies to play: grid, random, suggest, suggest-haptic")
      ->delimiter(',')
      ->capture_default_str()
      ->check(CLI::IsMember({"grid", "random", "suggest", "suggest-haptic"}));
  sub.add_option("--runs", a->runs, "Seeded campaigns per strategy")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  sub.add_option("--budget", a->budget,
                 "Pushes per campaign (0: one per lattice cell)")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  sub.add_option(
         "--initial", a->initial,
         "Cells of the GP searches' space-filling start (maximin from a "
         "random cell)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  sub.add_option("--noise", a->noise,
                 "Scale of the push noise of each network (from --pushes, or "
                 "the residual of training.mse; 0: noise-free)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  add_search_options(sub, a->search,
                     "The suggest strategies' surrogate: features (a GP per "
                     "feature of the reward) or reward (a GP of the reward)");
  sub.add_option("--seed", a->seed, "Seed of the designs and the push noise")
      ->capture_default_str();
  add_common_options(sub, a->common);
  return [a] { return run_explore(*a); };
}

}  // namespace pushlab
