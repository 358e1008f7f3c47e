// pushlab fit PUSHES.csv -o OUT: the laws of chapters 3 and 4 with their
// uncertainty (docs/cli.md "pushlab fit", docs/methods.md sections 3 and 5):
// the distance laws, the direction law (with --model beside the hybrid model's
// prediction), the stiffness law, the force balance (with extract's
// fingers.csv), the haptic map Tr_H and the manipulation comparison of Table
// 4.2 (with --compare, a second manipulation's table). The fitting is
// pushlab/models/law_fits.h; this file is the command line, the messages and
// the outputs.
//
// A law the table cannot support (one distance, one push angle, no spring
// columns, no fingers.csv) is skipped with a message under --law all and is
// an error (exit 2) when asked for by name: never a number that only looks
// fine.

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>
#include <optional>

#include "command.h"
#include "fit.h"
#include "pushlab/io/csv_reader.h"
#include "pushlab/io/finger_table_reader.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/output_dir.h"
#include "pushlab/io/provenance.h"
#include "pushlab/io/push_table_reader.h"
#include "pushlab/models/direction_fit.h"
#include "pushlab/models/law_fits.h"
#include "pushlab/models/push_support_model.h"
#include "usage_error.h"

namespace pushlab {
namespace {

struct FitArgs {
  std::string pushes, out;
  std::string law = "all";
  std::string loss = "l2";
  bool by_means = false;
  bool offset = false;
  long bootstrap = 0;
  std::optional<double> theta, distance;  // the direction law's group
  std::string model;    // --model: hybrid-model YAML for the direction law
  std::string compare;  // --compare: a second manipulation's pushes.csv
  std::string fingers;  // --fingers: fingers.csv, else the one beside pushes
  CommonOptions common;
};

FitLoss parse_loss(const std::string& name) {
  if (name == "huber") return FitLoss::kHuber;
  if (name == "cauchy") return FitLoss::kCauchy;
  return FitLoss::kL2;
}

// The bootstrap's percentile intervals, in the equation's form.
void print_bootstrap(const FitResult& result) {
  const BootstrapResult& b = *result.bootstrap;
  std::vector<std::string> values;
  for (size_t k = 0; k < b.params.size(); ++k) {
    const ColumnSymbol s = param_symbol(result, k);
    values.push_back(
        fmt::format("{} (se {})",
                    value_text(s.symbol, result.fit.params[k].value,
                               b.params[k].ci_low, b.params[k].ci_high, s.unit),
                    signed_number(b.params[k].se)));
  }
  fmt::print("  bootstrap ({} resamples, {} failed): {}\n", b.resamples,
             b.failed, fmt::join(values, ", "));
}

void print_fit(const FitResult& result) {
  if (result.law == "comparison") {
    fmt::print("comparison {} (n = {} manipulations, {} pushes left out)\n",
               equation_text(result), result.fit.n, result.left_out);
    for (const std::string& n : result.notes) fmt::print("  {}\n", n);
    return;
  }
  fmt::print(
      "{} {}: {} (n = {}, R² = {:.4g}, resid sd = {:.4g} {}, {} left "
      "out, loss {})\n",
      result.law, result.y, equation_text(result), result.fit.n, result.fit.r2,
      result.fit.resid_sd, column_symbol(result.y).unit, result.left_out,
      result.loss);
  if (result.theta_deg)
    fmt::print("  at θ = {} deg, P_l = {} mm\n",
               signed_number(*result.theta_deg),
               signed_number(*result.distance_mm));
  for (const DerivedQuantity& d : result.derived)
    fmt::print("  {}\n", derived_text(d));
  if (result.bootstrap) print_bootstrap(result);
  if (result.model) {
    fmt::print(
        "  hybrid model (Eq. 3.49, {}): δ = A·cos(α − φ), A = {} deg, φ = {} "
        "deg at P_l = {} mm, |C1 C2| = {} mm\n",
        result.model->file, signed_number(result.model->amplitude_deg),
        signed_number(result.model->phase_deg),
        signed_number(result.model->distance_mm),
        signed_number(result.model->contact_distance_mm));
  }
  for (const std::string& n : result.notes) fmt::print("  {}\n", n);
}

// The direction law's notes begin with the groups not fitted, named as the
// user picks one.
void note_unfitted_groups(FitResult& fit) {
  std::vector<std::string> notes;
  for (const auto& [theta, distance] : fit.unfitted_groups)
    notes.push_back(
        "not fitted (no more pushes; choose with --theta, "
        "--distance): " +
        fmt::format("θ = {:g} deg, P_l = {:g} mm", theta, distance));
  fit.notes.insert(fit.notes.begin(), notes.begin(), notes.end());
}

// The fingers.csv of the force balance: --fingers (which must exist), else
// extract's beside PUSHES.csv when there is one.
std::string fingers_path(const FitArgs& args) {
  if (!args.fingers.empty()) return args.fingers;
  const std::filesystem::path beside =
      std::filesystem::path(args.pushes).parent_path() / "fingers.csv";
  return std::filesystem::exists(beside) ? beside.string() : "";
}

// The force balance over `fingers` (none: the law is unsupported).
FitResult force_balance(const FitArgs& args, const CsvTable& csv,
                        const std::optional<FingerPeakTable>& fingers) {
  if (!fingers) {
    throw LawUnsupported(fmt::format(
        "no fingers.csv beside the table ({} does not exist; pushlab extract "
        "writes it, or give one with --fingers FILE)",
        (std::filesystem::path(args.pushes).parent_path() / "fingers.csv")
            .string()));
  }
  return force_balance_law(csv, *fingers);
}

// The laws --law asks for, fitted to PUSHES.csv; under --law all a law the
// table cannot support goes to `skipped`, asked for by name it is an error.
std::vector<FitResult> fit_laws(const FitArgs& args, const CsvTable& csv,
                                const PushTable& table, FitLoss loss,
                                const std::optional<FingerPeakTable>& fingers,
                                std::vector<std::string>& skipped) {
  const bool all = args.law == "all";
  std::vector<FitResult> fits;
  auto attempt = [&](const std::string& law, auto&& fit) {
    if (!all && args.law != law) return;
    try {
      fit();
    } catch (const LawUnsupported& e) {
      if (!all)
        throw_in_file(args.pushes, fmt::format("law {}: {}", law, e.what()));
      skipped.push_back(fmt::format("{}: {}", law, e.what()));
    }
  };
  attempt("distance", [&] {
    for (FitResult& f : distance_laws(csv, table, args.by_means, skipped))
      fits.push_back(std::move(f));
  });
  attempt("direction", [&] {
    FitResult f =
        direction_law(table, loss, args.offset, args.theta, args.distance);
    note_unfitted_groups(f);
    fits.push_back(std::move(f));
  });
  attempt("stiffness", [&] { fits.push_back(stiffness_law(csv)); });
  attempt("force_balance",
          [&] { fits.push_back(force_balance(args, csv, fingers)); });
  attempt("haptic_map", [&] { fits.push_back(haptic_map(table)); });
  // Under --law all only with a second table: a lone table's maxima are
  // asked for by name.
  if (args.law == "comparison" || !args.compare.empty()) {
    attempt("comparison",
            [&] { fits.push_back(comparison_law(args.pushes, csv, table)); });
  }
  return fits;
}

// --compare: the comparison law of the second table, after the first's.
void fit_compared(const std::string& compare, std::vector<FitResult>& fits) {
  const CsvTable other_csv = read_csv(compare);
  const PushTable other = read_push_table(other_csv);
  if (other.rows.empty())
    throw_in_file(compare, "no pushes: the table has only a header");
  try {
    FitResult r = comparison_law(compare, other_csv, other);
    if (!fits.empty() && fits.back().law == "comparison" &&
        fits.back().y == r.y)
      r.y += " (--compare)";  // two tables of one session name
    fits.push_back(std::move(r));
  } catch (const LawUnsupported& e) {
    throw_in_file(compare, fmt::format("law comparison: {}", e.what()));
  }
}

// --model beside every direction law fitted; a warning when there is none.
void add_models(const std::string& file, const PushSupportInput& model,
                std::vector<FitResult>& fits) {
  bool used = false;
  for (FitResult& f : fits) {
    add_model(f, file, model);
    used = used || f.model;
  }
  if (!used)
    spdlog::warn("--model {}: no direction law was fitted to set it beside",
                 file);
}

void record_options(const FitArgs& args, const std::string& fingers,
                    Provenance& provenance) {
  provenance.add_input(args.pushes);
  if (!fingers.empty()) provenance.add_input(fingers);
  if (!args.compare.empty()) provenance.add_input(args.compare);
  if (!args.model.empty()) provenance.add_input(args.model);
  provenance.set_option("law", args.law);
  provenance.set_option("loss", args.loss);
  provenance.set_option("by_means", args.by_means);
  provenance.set_option("offset", args.offset);
  provenance.set_option("bootstrap", args.bootstrap);
  provenance.set_option("theta", args.theta ? nlohmann::json(*args.theta)
                                            : nlohmann::json(nullptr));
  provenance.set_option("distance", args.distance
                                        ? nlohmann::json(*args.distance)
                                        : nlohmann::json(nullptr));
  provenance.set_option("fingers", fingers.empty() ? nlohmann::json(nullptr)
                                                   : nlohmann::json(fingers));
  provenance.set_option("bootstrap_seed", kBootstrapSeed);
}

// fits.csv, fits.json, a figure per law (the comparisons in one) and
// provenance.json; returns the directory written.
std::string write_outputs(const std::string& dir,
                          const std::vector<FitResult>& fits,
                          const std::vector<std::string>& skipped,
                          const FitContext& context,
                          const Provenance& provenance) {
  OutputDir out(dir);
  out.write_text("fits.csv", fits_csv(fits));
  out.write_text("fits.json", fits_json(fits, skipped, context));
  std::vector<const FitResult*> compared;
  for (const FitResult& f : fits) {
    if (f.law == "comparison") {
      compared.push_back(&f);
      continue;
    }
    plot_fit(out.path(f.law + "_" + f.y + ".png").string(), f, context);
  }
  if (!compared.empty())
    plot_comparison(out.path("comparison_trans_mm.png").string(), compared);
  const FitResult* delta = nullptr;
  const FitResult* rot_err = nullptr;
  for (const FitResult& f : fits) {
    if (f.law != "distance") continue;
    if (f.y == "delta_deg") delta = &f;
    if (f.y == "rot_err_deg") rot_err = &f;
  }
  if (delta && rot_err) {
    plot_attitude(out.path("distance_attitude.png").string(), *delta, *rot_err,
                  context);
  }
  out.write_text("provenance.json", provenance.dump());
  out.commit();
  return out.dir().string();
}

int run_fit(const FitArgs& args) {
  Provenance provenance("fit", command_line());
  const CsvTable csv = read_csv(args.pushes);
  const PushTable table = read_push_table(csv);
  if (table.rows.empty())
    throw_in_file(args.pushes, "no pushes: the table has only a header");
  const FitLoss loss = parse_loss(args.loss);
  const bool all = args.law == "all";
  std::optional<PushSupportInput> model;
  if (!args.model.empty()) model = read_push_support_input(args.model);
  if (!args.compare.empty() && !all && args.law != "comparison")
    throw UsageError("--compare goes with --law comparison or all");
  if (!args.model.empty() && !all && args.law != "direction")
    throw UsageError("--model goes with --law direction or all");
  if (!args.fingers.empty() && !all && args.law != "force_balance")
    throw UsageError("--fingers goes with --law force_balance or all");
  const std::string fingers_file =
      all || args.law == "force_balance" ? fingers_path(args) : "";
  std::optional<FingerPeakTable> fingers;
  if (!fingers_file.empty()) fingers = read_finger_peaks(fingers_file);

  std::vector<std::string> skipped;
  std::vector<FitResult> fits =
      fit_laws(args, csv, table, loss, fingers, skipped);
  if (!args.compare.empty()) fit_compared(args.compare, fits);
  if (model) add_models(args.model, *model, fits);
  for (FitResult& f : fits) add_bootstrap(f, args.bootstrap, loss, args.offset);
  if (fits.empty()) {
    throw_in_file(args.pushes, fmt::format("no law could be fitted: {}",
                                           fmt::join(skipped, "; ")));
  }

  record_options(args, fingers_file, provenance);
  const FitContext context{table_session_name(table), args.pushes};
  const std::string dir =
      write_outputs(args.out, fits, skipped, context, provenance);
  if (!args.common.quiet) {
    for (const FitResult& f : fits) print_fit(f);
    for (const std::string& s : skipped) fmt::print("skipped {}\n", s);
    fmt::print("-> {}\n", dir);
  }
  return 0;
}

}  // namespace

std::function<int()> setup_fit_command(CLI::App& sub) {
  auto args = std::make_shared<FitArgs>();
  sub.add_option("pushes", args->pushes,
                 "pushes.csv (pushlab extract's output)")
      ->required();
  sub.add_option("-o,--out", args->out, "Output directory")->required();
  sub.add_option("--law", args->law,
                 "distance, direction, stiffness, force_balance, haptic_map, "
                 "comparison or all (default: every law the table supports; "
                 "comparison only with --compare)")
      ->check(
          CLI::IsMember({"distance", "direction", "stiffness", "force_balance",
                         "haptic_map", "comparison", "all"}));
  sub.add_option("--loss", args->loss,
                 "Loss of the direction fit: l2, huber or cauchy (robust "
                 "against slips); the linear laws are least squares")
      ->check(CLI::IsMember({"l2", "huber", "cauchy"}));
  sub.add_flag("--by-means", args->by_means,
               "Fit the distance laws over the per-distance means, as the "
               "thesis does");
  sub.add_flag("--offset", args->offset,
               "Direction law with a constant: A cos(alpha - phi) + c");
  sub.add_option("--theta", args->theta,
                 "Direction law: fit the pushes at this theta (deg)");
  sub.add_option("--distance", args->distance,
                 "Direction law: fit the pushes at this P_l (mm)");
  sub.add_option("--bootstrap", args->bootstrap,
                 "Also case-resampling bootstrap intervals from N resamples "
                 "(fixed seed: the same every run), in fits.json")
      ->check(CLI::Range(0L, 1000000L));
  sub.add_option("--model", args->model,
                 "Hybrid-model YAML (pushlab model's input): its direction "
                 "law delta = S_p / |C1 C2| cos(alpha) (Eq. 3.49) at the "
                 "fitted P_l beside the fitted one, in fits.json and the "
                 "direction figure");
  sub.add_option("--compare", args->compare,
                 "A second manipulation's pushes.csv (e.g. virtual-frame "
                 "beside enhanced): law comparison (Table 4.2) for both: "
                 "max rotation, position error there, mm per degree, mean "
                 "over each table's sequences");
  sub.add_option("--fingers", args->fingers,
                 "fingers.csv (pushlab extract's) for the force balance: the "
                 "thumb's peak PDC against index + ring (default: the "
                 "fingers.csv beside PUSHES.csv, when there is one)");
  add_common_options(sub, args->common);
  return [args] { return run_fit(*args); };
}

}  // namespace pushlab
