// pushlab suggest PUSHES.csv -o OUT: from the pushes done so far, the next
// push direction(s) and the believed best one (thesis section 6.3, "Haptic
// efficient"; docs/methods.md section 10, docs/cli.md).

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <memory>

#include "command.h"
#include "lattice_option.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/output_dir.h"
#include "pushlab/io/provenance.h"
#include "pushlab/io/push_table_reader.h"
#include "reward_map.h"
#include "reward_options.h"
#include "search_options.h"
#include "suggest.h"
#include "usage_error.h"

namespace pushlab {
namespace {

struct SuggestArgs {
  std::string pushes, out;
  RewardOptions rewards;
  std::string reward = "combined";
  std::string theta, alpha, distance;
  SearchCliOptions search;
  int batch = 1;
  int draws = 1000;
  uint64_t seed = 1;
  CommonOptions common;
};

RewardKind reward_kind(const std::string& key) {
  for (RewardKind kind : kRewardKinds) {
    if (key == reward_key(kind)) return kind;
  }
  throw UsageError("--reward " + key + ": expected combined, haptic or visual");
}

void print_search(const DirectionSearch& search,
                  const DirectionLattice& lattice,
                  const SuggestContext& context, const std::string& out) {
  const char* symbol = reward_names(context.reward).symbol;
  fmt::print("{} of {} pushes have {} -> {}\n", context.used, context.pushes,
             symbol, out);
  int rank = 0;
  for (const DirectionSuggestion& g : search.suggestions) {
    const Eigen::Vector3d c = lattice.command(g.cell);
    fmt::print(
        "  next {}: ({:g}, {:g}) at P_l = {:g} mm, {} = {:.4g} +- "
        "{:.3g}, acquisition {:.3g}\n",
        ++rank, c[0], c[1], c[2], symbol, g.mean, g.sd, g.acquisition);
  }
  const BelievedBest& b = search.best;
  const Eigen::Vector3d c = lattice.command(b.cell);
  fmt::print(
      "  believed best ({:g}, {:g}) at P_l = {:g} mm: {} = {:.4g} +- "
      "{:.3g}{}\n",
      c[0], c[1], c[2], symbol, b.mean, b.sd,
      b.interval ? fmt::format(", P(best) = {:.2f}, 95 % theta [{:g}, {:g}], "
                               "alpha [{:g}, {:g}]",
                               *b.probability, (*b.interval)[0][0],
                               (*b.interval)[0][1], (*b.interval)[1][0],
                               (*b.interval)[1][1])
                 : "");
}

SearchSettings search_settings(const SuggestArgs& a) {
  SearchSettings s;
  apply_search_options(a.search, s);
  s.batch = a.batch;
  s.best_draws = a.draws;
  s.seed = a.seed;
  return s;
}

int run_suggest(const SuggestArgs& a) {
  Provenance provenance("suggest", command_line());
  SuggestContext context;
  context.reward = reward_kind(a.reward);
  bool defaults_only = true;
  context.settings = resolve_reward_options(a.rewards, &defaults_only);
  context.settings_text = reward_settings_text(context.settings, defaults_only);
  context.search = search_settings(a);
  const PushTable table = read_push_table(a.pushes);
  if (table.rows.empty())
    throw_in_file(a.pushes, "no pushes: the table has only a header");
  context.session = table_session_name(table);
  context.pushes = static_cast<long>(table.rows.size());
  long left_out = 0;
  context.observations = reward_observations(table.rows, context.settings,
                                             context.reward, &left_out);
  context.used = context.pushes - left_out;
  if (context.used == 0) {
    throw_in_file(
        a.pushes,
        fmt::format("no push has what {} needs: all {} pushes have {}",
                    reward_names(context.reward).symbol, context.pushes,
                    left_out_reason(context.reward)));
  }
  const std::string options[] = {a.theta, a.alpha, a.distance};
  const char* flags[] = {"--theta", "--alpha", "--distance"};
  for (int k = 0; k < 3; ++k) {
    const auto given = parse_lattice_axis(options[k], flags[k]);
    context.axes[k] = given ? *given : axis_of_pushes(table.rows, k, a.pushes);
    context.sources[k] = given ? "option" : "table";
  }
  const DirectionLattice lattice =
      make_lattice(context.axes[0], context.axes[1], context.axes[2]);
  require_lattice_size(lattice, kMaxSuggestCells);
  spdlog::debug("{} pushes with the reward, {} lattice cells", context.used,
                lattice.size());
  const auto start = std::chrono::steady_clock::now();
  auto elapsed_ms = [&] {
    return std::chrono::duration<double, std::milli>(
               std::chrono::steady_clock::now() - start)
        .count();
  };
  const DirectionSearch search =
      search_directions(context.observations, lattice, context.search);
  spdlog::debug("GP fit, suggestions and best: {:.1f} ms", elapsed_ms());

  provenance.add_input(a.pushes);
  provenance.set_option("reward", a.reward);
  set_reward_provenance(provenance, context.settings);
  for (int k = 0; k < 3; ++k) {
    provenance.set_option(
        flags[k] + 2,
        std::vector<double>{context.axes[k].lo, context.axes[k].hi,
                            context.axes[k].step});
  }
  provenance.set_option("surrogate", a.search.surrogate);
  provenance.set_option("acquisition", a.search.acquisition);
  provenance.set_option("xi", a.search.xi);
  provenance.set_option("kappa", a.search.kappa);
  provenance.set_option("k", a.batch);
  provenance.set_option("draws", a.draws);
  provenance.set_option("seed", a.seed);
  OutputDir out(a.out);
  out.write_text("suggest.csv", suggest_csv(search, lattice));
  out.write_text("surrogate.csv", surrogate_csv(search, lattice, context));
  out.write_text("suggest.json", suggest_json(search, lattice, context));
  plot_suggest(out.path("suggest.png").string(), search, lattice, context);
  spdlog::debug("outputs and suggest.png: {:.1f} ms in all", elapsed_ms());
  out.write_text("provenance.json", provenance.dump());
  out.commit();
  if (!a.common.quiet) print_search(search, lattice, context, a.out);
  return 0;
}

}  // namespace

std::function<int()> setup_suggest_command(CLI::App& sub) {
  auto a = std::make_shared<SuggestArgs>();
  sub.add_option("pushes", a->pushes,
                 "pushes.csv of the pushes done so far (extract's output)")
      ->required();
  sub.add_option("-o,--out", a->out, "Output directory")->required();
  sub.add_option("--reward", a->reward,
                 "The reward to maximise: combined (R_total), haptic (R_H "
                 "alone) or visual (R_V)")
      ->capture_default_str()
      ->check(CLI::IsMember({"combined", "haptic", "visual"}));
  add_reward_options(sub, a->rewards);
  sub.add_option("--theta", a->theta,
                 "The hand's theta range MIN,MAX,STEP (deg), or one value; "
                 "default: the table's grid");
  sub.add_option("--alpha", a->alpha,
                 "The hand's alpha range MIN,MAX,STEP (deg), or one value; "
                 "default: the table's grid");
  sub.add_option("--distance", a->distance,
                 "The push distances P_l MIN,MAX,STEP (mm), or one value; "
                 "default: the table's");
  sub.add_option("-k,--batch", a->batch,
                 "Suggestions to return (after the first by the kriging "
                 "believer)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  add_search_options(sub, a->search,
                     "features (a GP per feature the reward is computed "
                     "from, the reward by Monte Carlo over them) or reward "
                     "(a GP of the reward itself)");
  sub.add_option("--draws", a->draws,
                 "Posterior draws for the believed best's interval (0: none)")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  sub.add_option("--seed", a->seed, "Seed of the posterior draws")
      ->capture_default_str();
  add_common_options(sub, a->common);
  return [a] { return run_suggest(*a); };
}

}  // namespace pushlab
