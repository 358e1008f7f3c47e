// pushlab reward-map PUSHES.csv -o OUT: haptic, visual and combined rewards
// over the push directions (docs/methods.md section 2), their maxima and
// sub-grid optimum, the rotation axes and the covariance diagram (docs/cli.md).
//
// Several push distances: --distance picks one; without it every distance
// gets its own map in OUT/distance_<P_l>mm/ (the same file names as a
// single map), and the covariance diagram at OUT/ covers all pushes, P_l
// among its variables (Fig. 4.15). With one distance everything is in OUT/.

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <set>

#include "command.h"
#include "pushlab/io/csv_reader.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/output_dir.h"
#include "pushlab/io/provenance.h"
#include "pushlab/io/push_table_reader.h"
#include "pushlab/rewards/reward_map.h"
#include "pushlab/rewards/sensitivity.h"
#include "pushlab/rewards/subgrid_bootstrap.h"
#include "reward_map.h"
#include "reward_options.h"
#include "usage_error.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

struct RewardMapArgs {
  std::string pushes;
  std::string out;
  RewardOptions rewards;
  std::optional<double> distance;
  bool sensitivity = false;
  long resamples = kSubgridResamples;
  std::uint64_t seed = kSubgridSeed;
  CommonOptions common;
};

std::string distance_dir(double mm) {
  return fmt::format("distance_{:g}mm", mm);
}

// Stops with exit 2 when a reward has no usable push (issue 4: never a map
// of nothing).
// The push-table columns a reward is computed from.
std::vector<std::string> needed_columns(RewardKind kind) {
  std::vector<std::string> haptic{"pk1", "pk2", "pk4"},
      visual{"vr_x", "vr_y", "vr_z"};
  if (kind == RewardKind::kHaptic) return haptic;
  if (kind == RewardKind::kVisual) return visual;
  haptic.insert(haptic.end(), visual.begin(), visual.end());
  return haptic;
}

void require_every_reward(const RewardMap& map, const PushTable& table,
                          const std::string& file, bool several) {
  for (RewardKind kind : kRewardKinds) {
    if (map.used[index_of(kind)] > 0) continue;
    const std::string absent = absent_columns_text(table, needed_columns(kind));
    if (!absent.empty()) {
      throw_in_file(file,
                    fmt::format("{} needs {}: {}", reward_names(kind).symbol,
                                fmt::join(needed_columns(kind), ", "), absent));
    }
    throw_in_file(
        file,
        fmt::format(
            "no push{} has what {} needs: all {} pushes have {}",
            several ? fmt::format(" at P_l = {:g} mm", map.distance_mm) : "",
            reward_names(kind).symbol, map.pushes.size(),
            left_out_reason(kind)));
  }
}

// Commanded directions come from a grid: scattered ones would make a
// lattice of every distinct theta with every distinct alpha, too large to
// hold (a bad table, e.g. measured angles in the command columns).
void require_grid(const std::vector<PushRow>& rows, const std::string& file,
                  double distance_mm) {
  std::set<double> thetas, alphas;
  for (const PushRow& p : rows) {
    thetas.insert(p.theta_deg);
    alphas.insert(p.alpha_deg);
  }
  constexpr size_t kMaxLattice = 1000000;
  if (thetas.size() * alphas.size() > kMaxLattice) {
    throw_in_file(file,
                  fmt::format("the pushes at P_l = {:g} mm have {} distinct "
                              "theta_deg and {} distinct alpha_deg values: "
                              "expected commanded directions on a grid",
                              distance_mm, thetas.size(), alphas.size()));
  }
}

// ", 95 % theta [a, b], alpha [c, d]" where the bootstrap gave intervals.
std::string interval_text(const SubgridOptimum& sub) {
  if (!sub.spread) return "";
  std::string text;
  for (const auto& [name, axis] :
       {std::pair{"theta", sub.spread->x}, std::pair{"alpha", sub.spread->y}}) {
    if (!axis) continue;
    text += fmt::format("{} {} [{:.2f}, {:.2f}]", text.empty() ? "" : ",", name,
                        axis->ci_low, axis->ci_high);
  }
  return text.empty() ? ", no interval" : ", 95 %" + text;
}

void print_map(const RewardMap& map, const std::string& where) {
  fmt::print("P_l = {:g} mm: {} pushes in {} cells -> {}\n", map.distance_mm,
             map.pushes.size(), map.cells.size(), where);
  for (RewardKind kind : kRewardKinds) {
    const RewardOptimum& o = map.optimum[index_of(kind)];
    const long border =
        std::count_if(o.local_maxima.begin(), o.local_maxima.end(),
                      [](const GridPoint& p) { return p.on_border; });
    fmt::print(
        "  {:<8} best ({:g}, {:g}) = {:.4g}{}; sub-grid ({:.2f}, {:.2f}) = "
        "{:.4g} [{}]{}; {} local maxima ({} on the border); {} of {} pushes "
        "used, {} left out\n",
        reward_key(kind), o.grid->x, o.grid->y, o.grid->value,
        o.grid->on_border ? " (on the border)" : "", o.subgrid.x, o.subgrid.y,
        o.subgrid.value, o.subgrid.model, interval_text(o.subgrid),
        o.local_maxima.size(), border, map.used[index_of(kind)],
        map.pushes.size(), map.left_out(kind));
  }
}

void print_sensitivity(const std::vector<SensitivityResult>& results) {
  long same = 0, near = 0, bump = 0;
  for (const SensitivityResult& r : results) {
    const auto& h = r.map.optimum[index_of(RewardKind::kHaptic)].grid;
    const auto& c = r.map.optimum[index_of(RewardKind::kCombined)].grid;
    same += !r.combined_moved;
    near += r.combined_shift <= 1;
    bump += r.haptic_maximum_near_base_best;
    fmt::print(
        "  pK' {:<12} [{:g}, {:g}, {:g}]: haptic best ({:g}, {:g}){}, "
        "combined best ({:g}, {:g}){}{}\n",
        r.member.name, r.member.pk_ref[0], r.member.pk_ref[1],
        r.member.pk_ref[2], h->x, h->y, r.haptic_moved ? " (moved)" : "", c->x,
        c->y,
        r.combined_moved ? fmt::format(" (moved {} cell{})", r.combined_shift,
                                       r.combined_shift == 1 ? "" : "s")
                         : "",
        r.haptic_maximum_near_base_best
            ? ""
            : "; no R_H maximum within one cell of the base best");
  }
  const size_t n = results.size();
  fmt::print(
      "  sensitivity over {} pK': best combined cell the same in {}, within "
      "one cell in {}; an R_H local maximum within one cell of it in {}{}\n",
      n, same, near, bump,
      near == static_cast<long>(n) && bump == static_cast<long>(n)
          ? " -- stable, as the thesis found (Figs. 4.18, 4.23)"
          : " -- NOT stable");
}

// Logs (-v) how long each output took: the figures dominate the run time.
class StepTimer {
 public:
  void done(const std::string& what) {
    const auto now = std::chrono::steady_clock::now();
    spdlog::debug(
        "{}: {:.1f} ms", what,
        std::chrono::duration<double, std::milli>(now - last_).count());
    last_ = now;
  }

 private:
  std::chrono::steady_clock::time_point last_ =
      std::chrono::steady_clock::now();
};

// Everything of one map into `prefix` ("" or "distance_4mm/").
void write_map(OutputDir& out, const std::string& prefix, const RewardMap& map,
               const MapContext& context, bool sensitivity, bool quiet,
               StepTimer& timer) {
  out.write_text(prefix + "reward_grid.csv", reward_grid_csv(map));
  out.write_text(prefix + "best.json", best_json(map, context));
  timer.done(prefix + "reward_grid.csv, best.json");
  for (RewardKind kind : kRewardKinds) {
    const std::string file = prefix + reward_names(kind).file_stem + ".png";
    plot_reward_heatmap(out.path(file).string(), map, kind, context);
    timer.done(file);
  }
  plot_rotation_axes(out.path(prefix + "rotation_axes.png").string(), map,
                     context);
  timer.done(prefix + "rotation_axes.png");
  if (!quiet)
    print_map(map, prefix.empty() ? out.dir().string()
                                  : (out.dir() / prefix).string());
  if (!sensitivity) return;
  const std::vector<SensitivityResult> results = pk_ref_sensitivity(map);
  out.write_text(prefix + "sensitivity.csv", sensitivity_csv(results));
  plot_sensitivity_overview(out.path(prefix + "sensitivity.png").string(),
                            results, context);
  for (const SensitivityResult& r : results) {
    if (r.member.name == "base") continue;  // the maps above
    const std::string member = prefix + "sensitivity/" + r.member.name + "_";
    MapContext c = context;
    c.settings = reward_settings_text(r.map.settings, false) + " (" +
                 r.member.description + ")";
    // Its grid (all three rewards) and its haptic map, the figure the
    // thesis shows per pK' (Figs. 4.18, 4.23); pK' changes only R_H and
    // R_total.
    out.write_text(member + "reward_grid.csv", reward_grid_csv(r.map));
    const std::string haptic_file =
        member + reward_names(RewardKind::kHaptic).file_stem + ".png";
    plot_reward_heatmap(out.path(haptic_file).string(), r.map,
                        RewardKind::kHaptic, c);
  }
  timer.done(prefix + "sensitivity");
  if (!quiet) print_sensitivity(results);
}

int run_reward_map(const RewardMapArgs& args) {
  StepTimer timer;
  Provenance provenance("reward-map", command_line());
  bool defaults_only = true;
  const RewardSettings settings =
      resolve_reward_options(args.rewards, &defaults_only);

  const PushTable table = read_push_table(args.pushes);
  if (table.rows.empty())
    throw_in_file(args.pushes, "no pushes: the table has only a header");
  std::vector<double> distances = push_distances(table.rows);
  if (args.distance) {
    const auto it =
        std::find_if(distances.begin(), distances.end(), [&](double d) {
          return std::fabs(d - *args.distance) <=
                 1e-9 * std::max(1.0, std::fabs(d));
        });
    if (it == distances.end()) {
      throw UsageError(fmt::format(
          "--distance {:g}: {} has no pushes at that distance (it has P_l = "
          "{} mm)",
          *args.distance, args.pushes, fmt::join(distances, ", ")));
    }
    distances = {*it};
  }
  const bool several = distances.size() > 1;

  if (args.resamples == 1) {
    throw UsageError(
        "--bootstrap 1: expected 0 (no intervals) or at least 2 resamples");
  }
  MapContext context{table_session_name(table),
                     reward_settings_text(settings, defaults_only)};
  // Compute (and check) every map before writing anything.
  std::vector<RewardMap> maps;
  std::vector<PushRow> selected;
  for (double d : distances) {
    std::vector<PushRow> rows = pushes_at(table.rows, d);
    require_grid(rows, args.pushes, d);
    selected.insert(selected.end(), rows.begin(), rows.end());
    maps.push_back(compute_reward_map(std::move(rows), settings, d));
    require_every_reward(maps.back(), table, args.pushes, several);
    if (args.resamples > 0)
      add_subgrid_bootstrap(maps.back(), args.resamples, args.seed);
  }

  provenance.add_input(args.pushes);
  set_reward_provenance(provenance, settings);
  provenance.set_option("distance", args.distance
                                        ? nlohmann::json(*args.distance)
                                        : nlohmann::json(nullptr));
  provenance.set_option("distances", distances);
  provenance.set_option("sensitivity", args.sensitivity);
  provenance.set_option("bootstrap", args.resamples);
  provenance.set_option("seed", args.seed);

  timer.done("read and computed " + std::to_string(table.rows.size()) +
             " pushes");
  OutputDir out(args.out);
  for (const RewardMap& map : maps) {
    write_map(out, several ? distance_dir(map.distance_mm) + "/" : "", map,
              context, args.sensitivity, args.common.quiet, timer);
  }
  const DiagramColumns columns = diagram_columns(selected, settings.axis);
  const CovarianceTables tables = covariance_tables(columns);
  out.write_text("covariance.csv", tables.covariance_csv);
  out.write_text("correlation.csv", tables.correlation_csv);
  plot_covariance_diagram(out.path("covariance.png").string(), columns, context,
                          selected.size());
  timer.done("covariance.png, .csv");
  out.write_text("provenance.json", provenance.dump());
  out.commit();
  return 0;
}

}  // namespace

std::function<int()> setup_reward_map_command(CLI::App& sub) {
  auto a = std::make_shared<RewardMapArgs>();
  sub.add_option("pushes", a->pushes, "pushes.csv (pushlab extract's output)")
      ->required();
  sub.add_option("-o,--out", a->out, "Output directory")->required();
  add_reward_options(sub, a->rewards);
  sub.add_option("--distance", a->distance,
                 "Map only the pushes at this P_l (mm); default: one map "
                 "per distance (in distance_<P_l>mm/ when several)");
  sub.add_flag("--sensitivity", a->sensitivity,
               "Also maps for a family of pK' (each element +-25 %, pk1' = "
               "mean pk1) and whether the best cell moves");
  sub.add_option("--bootstrap", a->resamples,
                 "Resamples of the pushes within each cell for the 95 % "
                 "interval of each sub-grid optimum (0: none)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--seed", a->seed,
                 "Seed of the sub-grid bootstrap (fixed default: the same "
                 "intervals every run)")
      ->capture_default_str();
  add_common_options(sub, a->common);
  return [a] { return run_reward_map(*a); };
}

}  // namespace pushlab
