// pushlab fit PUSHES.csv -o OUT: the laws of chapters 3 and 4 with their
// uncertainty (docs/cli.md "pushlab fit", docs/methods.md sections 3 and 5): the
// distance laws, the direction law (with --model beside the hybrid model's
// prediction), the stiffness law, the haptic map Tr_H and the manipulation
// comparison of Table 4.2 (with --compare, a second manipulation's table).
//
// A law the table cannot support (one distance, one push angle, no spring
// columns) is skipped with a message under --law all and is an error (exit
// 2) when asked for by name: never a number that only looks fine.

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>

#include "command.h"
#include "fit.h"
#include "pushlab/io/csv_reader.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/output_dir.h"
#include "pushlab/io/provenance.h"
#include "pushlab/io/push_table_reader.h"
#include "pushlab/models/bootstrap.h"
#include "pushlab/models/direction_fit.h"
#include "pushlab/models/linear_law.h"
#include "pushlab/models/manipulation_comparison.h"
#include "pushlab/models/push_support_model.h"
#include "pushlab/stats/student_t.h"
#include "usage_error.h"

namespace pushlab {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kRad = M_PI / 180.0;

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
  CommonOptions common;
};

// A law that cannot be fitted from this table: why, for the message.
struct Unsupported : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double value_or_nan(const std::optional<double>& v) { return v ? *v : kNan; }

// One straight-line law y(x) over all points, or over the means per x.
FitResult line_result(const std::string& law, const std::string& x_name,
                      const std::string& y_name, const std::vector<double>& x,
                      const std::vector<double>& y, bool by_means,
                      const std::vector<std::string>& sequence = {}) {
  FitResult r;
  r.law = law;
  r.x = x_name;
  r.y = y_name;
  r.loss = "l2";
  r.by_means = by_means;
  long present = 0;
  for (size_t i = 0; i < y.size(); ++i) present += !std::isnan(y[i]);
  if (present == 0)
    throw Unsupported(fmt::format("no push has a value for {}", y_name));
  try {
    if (by_means) {
      const GroupMeans g = means_by_x(x, y);
      LineLaw l = fit_line_law(g.x, g.mean);
      r.fit = l.fit;
      r.left_out = static_cast<long>(y.size()) - present;
      for (size_t i = 0; i < x.size(); ++i) {
        if (std::isnan(x[i]) || std::isnan(y[i])) continue;
        r.push_x.push_back(x[i]);
        r.push_y.push_back(y[i]);
        if (!sequence.empty()) r.push_sequence.push_back(sequence[i]);
      }
      r.notes.push_back(
          fmt::format("fitted over the means of {} pushes at {} distinct {}",
                      present, g.x.size(), x_name));
    } else {
      LineLaw l = fit_line_law(x, y);
      r.fit = l.fit;
      r.left_out = l.left_out;
    }
  } catch (const std::invalid_argument& e) {
    throw Unsupported(
        fmt::format("{} against {}: {}", y_name, x_name, e.what()));
  }
  return r;
}

// The sequence column of pushes.csv (manipulation sequences, kept apart in
// the figure of a fit over means), when the table has one.
std::vector<std::string> sequences(const CsvTable& csv) {
  const int c = csv.column("sequence");
  std::vector<std::string> out;
  if (c < 0) return out;
  for (const auto& row : csv.rows) out.push_back(row[c]);
  return out;
}

std::vector<FitResult> distance_laws(const PushTable& t, bool by_means,
                                     const std::vector<std::string>& sequence,
                                     std::vector<std::string>& skipped) {
  std::vector<double> x;
  std::vector<double> ys[3];
  for (const PushRow& p : t.rows) {
    x.push_back(p.distance_mm);
    ys[0].push_back(value_or_nan(p.pk1));
    ys[1].push_back(value_or_nan(p.delta_deg));
    ys[2].push_back(value_or_nan(p.trans_mm));
  }
  std::set<double> distances(x.begin(), x.end());
  if (distances.size() < 2) {
    throw Unsupported(fmt::format(
        "every push has distance_mm = {:g}: the distance law needs at least "
        "two push distances",
        *distances.begin()));
  }
  std::vector<FitResult> out;
  std::vector<std::string> reasons;
  const char* names[3] = {"pk1", "delta_deg", "trans_mm"};
  for (int k = 0; k < 3; ++k) {
    try {
      out.push_back(line_result("distance", "distance_mm", names[k], x, ys[k],
                                by_means, sequence));
    } catch (const Unsupported& e) {
      reasons.push_back(e.what());
    }
  }
  // All three failing is the law failing, with every reason; one feature
  // missing throughout (e.g. no haptic log) leaves the others.
  if (out.empty())
    throw Unsupported(fmt::format("{}", fmt::join(reasons, "; ")));
  for (const std::string& r : reasons) skipped.push_back("distance " + r);
  return out;
}

FitResult direction_law(const PushTable& t, FitLoss loss, bool offset,
                        std::optional<double> theta,
                        std::optional<double> distance) {
  // The law holds at fixed theta and P_l: fit the group (--theta,
  // --distance narrow it) with the most pushes over enough distinct alpha,
  // the first in (theta, P_l) order among equals; name the others.
  std::map<std::pair<double, double>, std::vector<const PushRow*>> groups;
  for (const PushRow& p : t.rows) {
    if (theta && std::fabs(p.theta_deg - *theta) > 1e-9) continue;
    if (distance && std::fabs(p.distance_mm - *distance) > 1e-9) continue;
    groups[{p.theta_deg, p.distance_mm}].push_back(&p);
  }
  if (groups.empty()) {
    throw Unsupported(fmt::format(
        "no push at{}{}", theta ? fmt::format(" theta = {:g}", *theta) : "",
        distance ? fmt::format(" P_l = {:g} mm", *distance) : ""));
  }
  const size_t needed = offset ? 3 : 2;
  const std::vector<const PushRow*>* best = nullptr;
  std::pair<double, double> best_key;
  std::vector<std::string> others;
  for (const auto& [key, rows] : groups) {
    std::set<double> alphas;
    for (const PushRow* p : rows) alphas.insert(p->alpha_deg);
    if (alphas.size() < needed) continue;
    if (!best || rows.size() > best->size()) {
      if (best)
        others.push_back(fmt::format("theta = {:g}, P_l = {:g} mm",
                                     best_key.first, best_key.second));
      best = &rows;
      best_key = key;
    } else {
      others.push_back(
          fmt::format("theta = {:g}, P_l = {:g} mm", key.first, key.second));
    }
  }
  if (!best) {
    std::set<double> alphas;
    for (const PushRow& p : t.rows) alphas.insert(p.alpha_deg);
    throw Unsupported(
        alphas.size() == 1
            ? fmt::format("every push has alpha_deg = {:g}: amplitude and "
                          "phase of the direction law are not identifiable",
                          *alphas.begin())
            : fmt::format("no (theta_deg, distance_mm) group has {} or more "
                          "distinct alpha_deg values",
                          needed));
  }
  std::vector<double> alpha, delta;
  for (const PushRow* p : *best) {
    alpha.push_back(p->alpha_deg);
    delta.push_back(value_or_nan(p->delta_deg));
  }
  FitResult r;
  r.law = "direction";
  r.x = "alpha_deg";
  r.y = "delta_deg";
  r.loss = loss_name(loss);
  r.theta_deg = best_key.first;
  r.distance_mm = best_key.second;
  try {
    const DirectionFit d = fit_direction(alpha, delta, {loss, offset});
    r.fit = d.fit;
    r.left_out = d.left_out;
    r.loss_scale = d.loss_scale;
  } catch (const std::invalid_argument& e) {
    throw Unsupported(
        fmt::format("delta_deg against alpha_deg at theta = "
                    "{:g}, P_l = {:g} mm: {}",
                    best_key.first, best_key.second, e.what()));
  }
  for (const auto& o : others)
    r.notes.push_back(
        "not fitted (no more pushes; choose with --theta, "
        "--distance): " +
        o);
  if (r.fit.params[0].ci_low <= 0) {
    r.notes.push_back(
        "the amplitude's 95 % interval includes 0: the phase (best alpha) "
        "is not identified by these pushes");
  }
  // Derived (docs/methods.md 3): the best push angle alpha = phi, and the
  // contact distance |b2 - b1| = P_l / A (A in rad); its interval maps A's
  // (the map is monotone), unbounded above when A's reaches 0.
  const FitParameter& a = r.fit.params[0];
  const FitParameter& phi = r.fit.params[1];
  r.derived.push_back({"best_alpha_deg", "deg", "alpha* = phase_deg", phi.value,
                       phi.se, phi.ci_low, phi.ci_high});
  const double pl = best_key.second;
  DerivedQuantity c{"contact_distance_mm",
                    "mm",
                    "|b2 - b1| = P_l / (amplitude in rad)",
                    pl / (a.value * kRad),
                    pl * a.se / (a.value * a.value * kRad),
                    std::nullopt,
                    std::nullopt};
  if (a.ci_high > 0) c.ci_low = pl / (a.ci_high * kRad);
  if (a.ci_low > 0) c.ci_high = pl / (a.ci_low * kRad);
  r.derived.push_back(c);
  return r;
}

// The spring finger's zeroed PDC against its displacement (section
// 4.6.2): columns spring_disp_mm and spring_pdc, when the table has them.
FitResult stiffness_law(const CsvTable& csv) {
  const int xc = csv.column("spring_disp_mm"), yc = csv.column("spring_pdc");
  if (xc < 0 || yc < 0) {
    throw Unsupported(fmt::format(
        "the table has no {}: the stiffness law needs spring_disp_mm and the "
        "spring finger's zeroed PDC (spring_pdc)",
        xc < 0 && yc < 0
            ? "spring_disp_mm nor spring_pdc column"
            : (xc < 0 ? "spring_disp_mm column" : "spring_pdc column")));
  }
  std::vector<double> x, y;
  for (size_t i = 0; i < csv.rows.size(); ++i) {
    x.push_back(value_or_nan(csv.optional_number(i, xc)));
    y.push_back(value_or_nan(csv.optional_number(i, yc)));
  }
  return line_result("stiffness", "spring_disp_mm", "spring_pdc", x, y, false);
}

FitResult haptic_map(const PushTable& t) {
  std::vector<std::vector<double>> columns(3);
  std::vector<double> y;
  for (const PushRow& p : t.rows) {
    columns[0].push_back(value_or_nan(p.pk1));
    columns[1].push_back(value_or_nan(p.pk2));
    columns[2].push_back(value_or_nan(p.pk4));
    y.push_back(value_or_nan(p.delta_deg));
  }
  FitResult r;
  r.law = "haptic_map";
  r.x = "pk1,pk2,pk4";
  r.y = "delta_deg";
  r.loss = "l2";
  try {
    const LinearMap m = fit_linear_map(columns, {"pk1", "pk2", "pk4"}, y);
    r.fit = m.fit;
    r.left_out = m.left_out;
    r.fitted = m.fitted;
  } catch (const std::invalid_argument& e) {
    throw Unsupported(
        fmt::format("delta_deg against [pk1, pk2, pk4, 1]: {}", e.what()));
  }
  return r;
}

// The comparison law (Table 4.2, docs/methods.md 5) of one manipulation table:
// per sequence the push of the largest |delta| and trans_mm there, their
// mean over sequences with a t interval. y names the manipulation (its
// session), x the columns read.
FitResult comparison_law(const std::string& file, const CsvTable& csv,
                         const PushTable& t) {
  ComparisonData d;
  d.table = file;
  d.sequence = sequences(csv);
  for (const PushRow& p : t.rows) {
    d.line.push_back(p.line);
    d.rotation_deg.push_back(p.delta_deg ? std::fabs(*p.delta_deg) : kNan);
    d.trans_mm.push_back(value_or_nan(p.trans_mm));
  }
  try {
    d.result = compare_manipulation(d.rotation_deg, d.trans_mm, d.sequence);
  } catch (const std::invalid_argument& e) {
    throw Unsupported(e.what());
  }
  const ManipulationComparison& c = d.result;
  FitResult r;
  r.law = "comparison";
  r.x = "delta_deg,trans_mm";
  r.y = table_session_name(t);
  r.loss = "";  // a mean and a maximum: no loss function
  r.fit.params = c.params;
  r.fit.n = c.n[0];
  r.fit.dof = c.n[0] - 1;
  r.fit.r2 = kNan;
  r.fit.resid_sd = c.sd[0];
  r.fit.t_quantile =
      c.n[0] > 1 ? student_t_quantile(0.975, c.n[0] - 1.0) : kNan;
  r.left_out = c.left_out;
  if (c.manipulations.size() == 1)
    r.notes.push_back(
        "one manipulation (sequence): its maxima have no interval");
  else
    r.notes.push_back(fmt::format(
        "mean over {} manipulations (sequences), t interval with {} dof",
        c.manipulations.size(), c.manipulations.size() - 1));
  if (c.n[1] < static_cast<long>(c.manipulations.size()))
    r.notes.push_back(fmt::format(
        "{} manipulation(s) without trans_mm at their maximum: left out of "
        "position_error_mm and mm_per_deg",
        static_cast<long>(c.manipulations.size()) - c.n[1]));
  r.comparison = std::move(d);
  return r;
}

// --model: the hybrid model's delta(alpha) = S_p / |C1 C2| cos(alpha) (Eq.
// 3.49) at the fitted group's P_l; the model file's own push (alpha, S_p)
// is not used here.
void add_model(FitResult& f, const std::string& file,
               const PushSupportInput& model) {
  if (f.law != "direction" || !f.distance_mm) return;
  const DirectionPrediction p = hybrid_direction_law(model, *f.distance_mm);
  f.model = DirectionModel{file, p.amplitude_deg, p.phase_deg,
                           p.contact_distance_mm, *f.distance_mm};
}

// The fixed seed of --bootstrap: the same resamples on every run.
constexpr std::uint64_t kBootstrapSeed = 20170;

// --bootstrap N: refits the law on case resamples of the points it used
// (for a fit over means, of the means). The haptic map keeps no design
// matrix here and is left out.
void add_bootstrap(FitResult& f, long resamples, FitLoss loss, bool offset) {
  if (resamples <= 0) return;
  if (f.law == "haptic_map") {
    f.notes.push_back("no bootstrap for the haptic map");
    return;
  }
  if (f.law == "comparison") return;  // maxima: nothing to resample
  const std::vector<double>& x = f.fit.x;
  const std::vector<double>& y = f.fit.y;
  const bool direction = f.law == "direction";
  f.bootstrap = case_bootstrap(
      x.size(), resamples, kBootstrapSeed,
      [&](const std::vector<size_t>& pick) {
        std::vector<double> bx, by, values;
        for (size_t i : pick) {
          bx.push_back(x[i]);
          by.push_back(y[i]);
        }
        const LawFit fit = direction ? fit_direction(bx, by, {loss, offset}).fit
                                     : fit_line_law(bx, by).fit;
        for (const FitParameter& p : fit.params) values.push_back(p.value);
        return values;
      });
}

FitLoss parse_loss(const std::string& s) {
  if (s == "huber") return FitLoss::kHuber;
  if (s == "cauchy") return FitLoss::kCauchy;
  return FitLoss::kL2;
}

void print_fit(const FitResult& f) {
  if (f.law == "comparison") {
    fmt::print("comparison {} (n = {} manipulations, {} pushes left out)\n",
               equation_text(f), f.fit.n, f.left_out);
    for (const std::string& n : f.notes) fmt::print("  {}\n", n);
    return;
  }
  fmt::print(
      "{} {}: {} (n = {}, R² = {:.4g}, resid sd = {:.4g}, {} left "
      "out, loss {})\n",
      f.law, f.y, equation_text(f), f.fit.n, f.fit.r2, f.fit.resid_sd,
      f.left_out, f.loss);
  if (f.theta_deg)
    fmt::print("  at theta = {:g} deg, P_l = {:g} mm\n", *f.theta_deg,
               *f.distance_mm);
  for (const DerivedQuantity& d : f.derived) {
    fmt::print("  {} = {:.4g} {} [{}, {}]\n", d.name, d.value, d.unit,
               d.ci_low ? fmt::format("{:.4g}", *d.ci_low) : "-inf",
               d.ci_high ? fmt::format("{:.4g}", *d.ci_high) : "inf");
  }
  if (f.bootstrap) {
    const BootstrapResult& b = *f.bootstrap;
    for (size_t k = 0; k < b.params.size(); ++k) {
      fmt::print(
          "  bootstrap {}: se {:.4g}, [{:.4g}, {:.4g}] ({} resamples, "
          "{} failed)\n",
          f.fit.params[k].name, b.params[k].se, b.params[k].ci_low,
          b.params[k].ci_high, b.resamples, b.failed);
    }
  }
  if (f.model) {
    fmt::print(
        "  hybrid model (3.49, {}): delta = {:.4g} cos(alpha - {:g}) at P_l = "
        "{:g} mm, |C1 C2| = {:.4g} mm\n",
        f.model->file, f.model->amplitude_deg, f.model->phase_deg,
        f.model->distance_mm, f.model->contact_distance_mm);
  }
  for (const std::string& n : f.notes) fmt::print("  {}\n", n);
}

int run_fit(const FitArgs& a) {
  Provenance provenance("fit", command_line());
  const CsvTable csv = read_csv(a.pushes);
  const PushTable table = read_push_table(csv);
  if (table.rows.empty())
    throw_in_file(a.pushes, "no pushes: the table has only a header");
  const FitLoss loss = parse_loss(a.loss);
  const bool all = a.law == "all";
  std::optional<PushSupportInput> model;
  if (!a.model.empty()) model = read_push_support_input(a.model);
  if (!a.compare.empty() && !all && a.law != "comparison")
    throw UsageError("--compare goes with --law comparison or all");
  if (!a.model.empty() && !all && a.law != "direction")
    throw UsageError("--model goes with --law direction or all");

  std::vector<FitResult> fits;
  std::vector<std::string> skipped;
  auto attempt = [&](const std::string& law, auto&& fit) {
    if (!all && a.law != law) return;
    try {
      fit();
    } catch (const Unsupported& e) {
      if (!all)
        throw_in_file(a.pushes, fmt::format("law {}: {}", law, e.what()));
      skipped.push_back(fmt::format("{}: {}", law, e.what()));
    }
  };
  attempt("distance", [&] {
    for (FitResult& f :
         distance_laws(table, a.by_means, sequences(csv), skipped))
      fits.push_back(std::move(f));
  });
  attempt("direction", [&] {
    fits.push_back(direction_law(table, loss, a.offset, a.theta, a.distance));
  });
  attempt("stiffness", [&] { fits.push_back(stiffness_law(csv)); });
  attempt("haptic_map", [&] { fits.push_back(haptic_map(table)); });
  // Under --law all only with a second table: a lone table's maxima are
  // asked for by name.
  if (a.law == "comparison" || !a.compare.empty()) {
    attempt("comparison",
            [&] { fits.push_back(comparison_law(a.pushes, csv, table)); });
  }
  if (!a.compare.empty()) {
    const CsvTable other_csv = read_csv(a.compare);
    const PushTable other = read_push_table(other_csv);
    if (other.rows.empty())
      throw_in_file(a.compare, "no pushes: the table has only a header");
    try {
      FitResult r = comparison_law(a.compare, other_csv, other);
      if (!fits.empty() && fits.back().law == "comparison" &&
          fits.back().y == r.y)
        r.y += " (--compare)";  // two tables of one session name
      fits.push_back(std::move(r));
    } catch (const Unsupported& e) {
      throw_in_file(a.compare, fmt::format("law comparison: {}", e.what()));
    }
  }
  if (model) {
    bool used = false;
    for (FitResult& f : fits) {
      add_model(f, a.model, *model);
      used = used || f.model;
    }
    if (!used)
      spdlog::warn("--model {}: no direction law was fitted to set it beside",
                   a.model);
  }
  for (FitResult& f : fits) add_bootstrap(f, a.bootstrap, loss, a.offset);
  if (fits.empty()) {
    throw_in_file(a.pushes, fmt::format("no law could be fitted: {}",
                                        fmt::join(skipped, "; ")));
  }

  provenance.add_input(a.pushes);
  if (!a.compare.empty()) provenance.add_input(a.compare);
  if (!a.model.empty()) provenance.add_input(a.model);
  provenance.set_option("law", a.law);
  provenance.set_option("loss", a.loss);
  provenance.set_option("by_means", a.by_means);
  provenance.set_option("offset", a.offset);
  provenance.set_option("bootstrap", a.bootstrap);
  provenance.set_option(
      "theta", a.theta ? nlohmann::json(*a.theta) : nlohmann::json(nullptr));
  provenance.set_option("distance", a.distance ? nlohmann::json(*a.distance)
                                               : nlohmann::json(nullptr));
  provenance.set_option("bootstrap_seed", kBootstrapSeed);
  const FitContext context{table_session_name(table), a.pushes};
  OutputDir out(a.out);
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
  out.write_text("provenance.json", provenance.dump());
  out.commit();
  if (!a.common.quiet) {
    for (const FitResult& f : fits) print_fit(f);
    for (const std::string& s : skipped) fmt::print("skipped {}\n", s);
    fmt::print("-> {}\n", out.dir().string());
  }
  return 0;
}

}  // namespace

std::function<int()> setup_fit_command(CLI::App& sub) {
  auto a = std::make_shared<FitArgs>();
  sub.add_option("pushes", a->pushes, "pushes.csv (pushlab extract's output)")
      ->required();
  sub.add_option("-o,--out", a->out, "Output directory")->required();
  sub.add_option("--law", a->law,
                 "distance, direction, stiffness, haptic_map, comparison or "
                 "all (default: every law the table supports; comparison "
                 "only with --compare)")
      ->check(CLI::IsMember({"distance", "direction", "stiffness", "haptic_map",
                             "comparison", "all"}));
  sub.add_option("--loss", a->loss,
                 "Loss of the direction fit: l2, huber or cauchy (robust "
                 "against slips); the linear laws are least squares")
      ->check(CLI::IsMember({"l2", "huber", "cauchy"}));
  sub.add_flag("--by-means", a->by_means,
               "Fit the distance laws over the per-distance means, as the "
               "thesis does");
  sub.add_flag("--offset", a->offset,
               "Direction law with a constant: A cos(alpha - phi) + c");
  sub.add_option("--theta", a->theta,
                 "Direction law: fit the pushes at this theta (deg)");
  sub.add_option("--distance", a->distance,
                 "Direction law: fit the pushes at this P_l (mm)");
  sub.add_option("--bootstrap", a->bootstrap,
                 "Also case-resampling bootstrap intervals from N resamples "
                 "(fixed seed: the same every run), in fits.json")
      ->check(CLI::Range(0L, 1000000L));
  sub.add_option("--model", a->model,
                 "Hybrid-model YAML (pushlab model's input): its direction "
                 "law delta = S_p / |C1 C2| cos(alpha) (Eq. 3.49) at the "
                 "fitted P_l beside the fitted one, in fits.json and the "
                 "direction figure");
  sub.add_option("--compare", a->compare,
                 "A second manipulation's pushes.csv (e.g. virtual-frame "
                 "beside enhanced): law comparison (Table 4.2) for both: "
                 "max rotation, position error there, mm per degree, mean "
                 "over each table's sequences");
  add_common_options(sub, a->common);
  return [a] { return run_fit(*a); };
}

}  // namespace pushlab
