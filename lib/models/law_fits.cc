#include "pushlab/models/law_fits.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <utility>

#include "pushlab/models/linear_law.h"
#include "pushlab/models/manipulation_comparison.h"
#include "pushlab/stats/student_t.h"

namespace pushlab {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kRad = M_PI / 180.0;

double value_or_nan(const std::optional<double>& value) {
  return value ? *value : kNan;
}

// One straight-line law y(x) over all points, or over the means per x.
FitResult line_result(const std::string& law, const std::string& x_name,
                      const std::string& y_name, const std::vector<double>& xs,
                      const std::vector<double>& ys, bool by_means,
                      const std::vector<std::string>& sequence = {}) {
  FitResult r;
  r.law = law;
  r.x = x_name;
  r.y = y_name;
  r.loss = "l2";
  r.by_means = by_means;
  long present = 0;
  for (size_t i = 0; i < ys.size(); ++i) present += !std::isnan(ys[i]);
  if (present == 0)
    throw LawUnsupported(fmt::format("no push has a value for {}", y_name));
  try {
    if (by_means) {
      const GroupMeans g = means_by_x(xs, ys);
      LineLaw l = fit_line_law(g.x, g.mean);
      r.fit = l.fit;
      r.left_out = static_cast<long>(ys.size()) - present;
      for (size_t i = 0; i < xs.size(); ++i) {
        if (std::isnan(xs[i]) || std::isnan(ys[i])) continue;
        r.push_x.push_back(xs[i]);
        r.push_y.push_back(ys[i]);
        if (!sequence.empty()) r.push_sequence.push_back(sequence[i]);
      }
      r.notes.push_back(
          fmt::format("fitted over the means of {} pushes at {} distinct "
                      "values of {}",
                      present, g.x.size(), x_name));
    } else {
      LineLaw l = fit_line_law(xs, ys);
      r.fit = l.fit;
      r.left_out = l.left_out;
    }
  } catch (const std::invalid_argument& e) {
    throw LawUnsupported(
        fmt::format("{} against {}: {}", y_name, x_name, e.what()));
  }
  return r;
}

using GroupKey = std::pair<double, double>;  // (theta_deg, distance_mm)
using Groups = std::map<GroupKey, std::vector<const PushRow*>>;

// The direction law's best group among `groups`: the most pushes over
// `needed` distinct alpha, the first in (theta, P_l) order among equals.
// The other groups with enough alpha go to `others`; nullptr when none has.
const Groups::value_type* best_direction_group(const Groups& groups,
                                               size_t needed,
                                               std::vector<GroupKey>& others) {
  const Groups::value_type* best = nullptr;
  for (const auto& group : groups) {
    std::set<double> alphas;
    for (const PushRow* p : group.second) alphas.insert(p->alpha_deg);
    if (alphas.size() < needed) continue;
    if (!best || group.second.size() > best->second.size()) {
      if (best) others.push_back(best->first);
      best = &group;
    } else {
      others.push_back(group.first);
    }
  }
  return best;
}

// Why no group could be fitted.
std::string no_direction_group(const PushTable& table, size_t needed) {
  std::set<double> alphas;
  for (const PushRow& p : table.rows) alphas.insert(p.alpha_deg);
  return alphas.size() == 1
             ? fmt::format(
                   "every push has alpha_deg = {:g}: amplitude and "
                   "phase of the direction law are not identifiable",
                   *alphas.begin())
             : fmt::format(
                   "no (theta_deg, distance_mm) group has {} or more "
                   "distinct alpha_deg values",
                   needed);
}

// Derived (docs/methods.md 3): the best push angle alpha = phi, and the
// contact distance |b2 - b1| = P_l / A (A in rad); its interval maps A's
// (the map is monotone), unbounded above when A's reaches 0.
void add_direction_derived(FitResult& result, double pl) {
  const FitParameter& a = result.fit.params[0];
  const FitParameter& phi = result.fit.params[1];
  result.derived.push_back({"best_alpha_deg", "best α = φ", "deg",
                            "alpha* = phase_deg", phi.value, phi.se, phi.ci_low,
                            phi.ci_high});
  DerivedQuantity c{"contact_distance_mm",
                    "|b2 − b1| = P_l / A",
                    "mm",
                    "|b2 - b1| = 180 P_l / (pi amplitude), amplitude in deg",
                    pl / (a.value * kRad),
                    pl * a.se / (a.value * a.value * kRad),
                    std::nullopt,
                    std::nullopt};
  if (a.ci_high > 0) c.ci_low = pl / (a.ci_high * kRad);
  if (a.ci_low > 0) c.ci_high = pl / (a.ci_low * kRad);
  result.derived.push_back(c);
}

}  // namespace

std::vector<std::string> push_sequences(const CsvTable& csv) {
  const int c = csv.column("sequence");
  std::vector<std::string> out;
  if (c < 0) return out;
  for (const auto& row : csv.rows) out.push_back(row[c]);
  return out;
}

double rotational_error_deg(double rot_deg, double delta_deg) {
  return std::sqrt(std::max(0.0, rot_deg * rot_deg - delta_deg * delta_deg));
}

std::vector<double> rotational_errors_deg(const CsvTable& csv,
                                          const PushTable& table) {
  const int rot = csv.column("rot_deg");
  std::vector<double> out;
  if (rot < 0) return out;
  for (size_t i = 0; i < table.rows.size(); ++i) {
    const std::optional<double> r = csv.optional_number(i, rot);
    const std::optional<double>& d = table.rows[i].delta_deg;
    out.push_back(r && d ? rotational_error_deg(*r, *d) : kNan);
  }
  return out;
}

std::vector<FitResult> distance_laws(const CsvTable& csv,
                                     const PushTable& table, bool by_means,
                                     std::vector<std::string>& skipped) {
  constexpr int kLaws = 4;
  const char* names[kLaws] = {"pk1", "delta_deg", "rot_err_deg", "trans_mm"};
  std::vector<double> x;
  std::vector<double> ys[kLaws];
  for (const PushRow& p : table.rows) {
    x.push_back(p.distance_mm);
    ys[0].push_back(value_or_nan(p.pk1));
    ys[1].push_back(value_or_nan(p.delta_deg));
    ys[3].push_back(value_or_nan(p.trans_mm));
  }
  ys[2] = rotational_errors_deg(csv, table);
  std::set<double> distances(x.begin(), x.end());
  if (distances.size() < 2) {
    throw LawUnsupported(fmt::format(
        "every push has distance_mm = {:g}: the distance law needs at least "
        "two push distances",
        *distances.begin()));
  }
  const std::vector<std::string> sequence = push_sequences(csv);
  std::vector<FitResult> out;
  std::vector<std::string> reasons;
  for (int k = 0; k < kLaws; ++k) {
    if (ys[k].empty()) {  // rot_err_deg of a table without rot_deg
      reasons.push_back(
          fmt::format("{}: the table has no rot_deg column", names[k]));
      continue;
    }
    try {
      out.push_back(line_result("distance", "distance_mm", names[k], x, ys[k],
                                by_means, sequence));
    } catch (const LawUnsupported& e) {
      reasons.push_back(e.what());
    }
  }
  // All failing is the law failing, with every reason; one feature
  // missing throughout (e.g. no haptic log) leaves the others.
  if (out.empty())
    throw LawUnsupported(fmt::format("{}", fmt::join(reasons, "; ")));
  for (const std::string& r : reasons) skipped.push_back("distance " + r);
  return out;
}

FitResult direction_law(const PushTable& table, FitLoss loss, bool offset,
                        std::optional<double> theta,
                        std::optional<double> distance) {
  const std::string absent = absent_columns_text(table, {"delta_deg"});
  if (!absent.empty()) {
    throw LawUnsupported("delta_deg against alpha_deg: " + absent +
                         " (the direction law's y)");
  }
  // The law holds at fixed theta and P_l: fit one group (theta and
  // distance narrow the choice) and name the others.
  Groups groups;
  for (const PushRow& p : table.rows) {
    if (theta && std::fabs(p.theta_deg - *theta) > 1e-9) continue;
    if (distance && std::fabs(p.distance_mm - *distance) > 1e-9) continue;
    groups[{p.theta_deg, p.distance_mm}].push_back(&p);
  }
  if (groups.empty()) {
    throw LawUnsupported(fmt::format(
        "no push at{}{}", theta ? fmt::format(" theta = {:g}", *theta) : "",
        distance ? fmt::format(" P_l = {:g} mm", *distance) : ""));
  }
  const size_t needed = offset ? 3 : 2;
  std::vector<GroupKey> others;
  const Groups::value_type* best = best_direction_group(groups, needed, others);
  if (!best) throw LawUnsupported(no_direction_group(table, needed));
  const GroupKey& best_key = best->first;
  std::vector<double> alpha, delta;
  for (const PushRow* p : best->second) {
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
    throw LawUnsupported(
        fmt::format("delta_deg against alpha_deg at theta = "
                    "{:g}, P_l = {:g} mm: {}",
                    best_key.first, best_key.second, e.what()));
  }
  r.unfitted_groups = others;
  if (r.fit.params[0].ci_low <= 0) {
    r.notes.push_back(
        "the amplitude's 95 % interval includes 0: the phase (best alpha) "
        "is not identified by these pushes");
  }
  add_direction_derived(r, best_key.second);
  return r;
}

FitResult stiffness_law(const CsvTable& csv) {
  const int xc = csv.column("spring_disp_mm"), yc = csv.column("spring_pdc");
  if (xc < 0 || yc < 0) {
    throw LawUnsupported(fmt::format(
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

namespace {

// (session, push_id) -> finger -> pdc_peak (NaN when empty).
using FingerPeaks =
    std::map<std::pair<std::string, long long>, std::map<std::string, double>>;

FingerPeaks peaks_by_push(const FingerPeakTable& fingers) {
  FingerPeaks peaks;
  for (const FingerPeakRow& f : fingers.rows)
    peaks[{f.session, f.push_id}][f.finger] = value_or_nan(f.pdc_peak);
  return peaks;
}

// The force balance needs rows of each of th, ff and rf.
void require_balance_fingers(const FingerPeakTable& fingers) {
  for (const char* finger : {"th", "ff", "rf"}) {
    const bool any =
        std::any_of(fingers.rows.begin(), fingers.rows.end(),
                    [&](const FingerPeakRow& f) { return f.finger == finger; });
    if (!any) {
      throw LawUnsupported(fmt::format(
          "no {} rows in {}: the force balance needs the pdc_peak of th, ff "
          "and rf (extract writes a finger's rows when the BioTac log has "
          "its {}_pdc column)",
          finger, fingers.file, finger));
    }
  }
}

}  // namespace

FitResult force_balance_law(const CsvTable& csv,
                            const FingerPeakTable& fingers) {
  require_balance_fingers(fingers);
  const int session = csv.column("session"), push_id = csv.column("push_id");
  if (session < 0 || push_id < 0) {
    throw LawUnsupported(fmt::format(
        "the table has no {} column to match the pushes of {} by (session, "
        "push_id)",
        session < 0 ? "session" : "push_id", fingers.file));
  }
  const FingerPeaks peaks = peaks_by_push(fingers);
  std::vector<double> x, y;
  long matched = 0;
  for (size_t i = 0; i < csv.rows.size(); ++i) {
    const auto it = peaks.find({csv.rows[i][session], csv.integer(i, push_id)});
    double th = kNan, ff = kNan, rf = kNan;
    if (it != peaks.end()) {
      ++matched;
      const auto& f = it->second;
      if (f.count("th")) th = f.at("th");
      if (f.count("ff")) ff = f.at("ff");
      if (f.count("rf")) rf = f.at("rf");
    }
    x.push_back(ff + rf);  // NaN when either is missing
    y.push_back(th);
  }
  if (matched == 0) {
    throw LawUnsupported(fmt::format(
        "no push of the table has rows in {} (matched by session and "
        "push_id)",
        fingers.file));
  }
  FitResult r = line_result("force_balance", "ff_pdc_peak+rf_pdc_peak",
                            "th_pdc_peak", x, y, false);
  const long unmatched = static_cast<long>(csv.rows.size()) - matched;
  if (unmatched > 0) {
    r.notes.push_back(fmt::format("{} push(es) without rows in {}: left out",
                                  unmatched, fingers.file));
  }
  r.notes.push_back(
      "thesis (Fig. 4.31): the thumb's contact force approximates the sum of "
      "the index and ring fingers' (slope 1, intercept 0)");
  return r;
}

FitResult haptic_map(const PushTable& table) {
  const std::string absent =
      absent_columns_text(table, {"pk1", "pk2", "pk4", "delta_deg"});
  if (!absent.empty()) {
    throw LawUnsupported(fmt::format(
        "delta_deg against [pk1, pk2, pk4, 1]: {} (the haptic map needs "
        "pk1, pk2, pk4 and delta_deg)",
        absent));
  }
  std::vector<std::vector<double>> columns(3);
  std::vector<double> y;
  for (const PushRow& p : table.rows) {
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
    throw LawUnsupported(
        fmt::format("delta_deg against [pk1, pk2, pk4, 1]: {}", e.what()));
  }
  return r;
}

// Per sequence the push of the largest |delta| and trans_mm there, their
// mean over sequences with a t interval. y names the manipulation (its
// session), x the columns read.
FitResult comparison_law(const std::string& file, const CsvTable& csv,
                         const PushTable& table) {
  ComparisonData d;
  d.table = file;
  d.sequence = push_sequences(csv);
  for (const PushRow& p : table.rows) {
    d.line.push_back(p.line);
    d.rotation_deg.push_back(p.delta_deg ? std::fabs(*p.delta_deg) : kNan);
    d.trans_mm.push_back(value_or_nan(p.trans_mm));
  }
  try {
    d.result = compare_manipulation(d.rotation_deg, d.trans_mm, d.sequence);
  } catch (const std::invalid_argument& e) {
    throw LawUnsupported(e.what());
  }
  const ManipulationComparison& c = d.result;
  FitResult r;
  r.law = "comparison";
  r.x = "delta_deg,trans_mm";
  r.y = table_session_name(table);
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

// The model file's own push (alpha, S_p) is not used here.
void add_model(FitResult& result, const std::string& file,
               const PushSupportInput& model) {
  if (result.law != "direction" || !result.distance_mm) return;
  const DirectionPrediction p =
      hybrid_direction_law(model, *result.distance_mm);
  result.model = DirectionModel{file, p.amplitude_deg, p.phase_deg,
                                p.contact_distance_mm, *result.distance_mm};
}

// Refits the law on case resamples of the points it used (for a fit over
// means, of the means). The haptic map keeps no design matrix here and is
// left out.
void add_bootstrap(FitResult& result, long resamples, FitLoss loss,
                   bool offset) {
  if (resamples <= 0) return;
  if (result.law == "haptic_map") {
    result.notes.push_back("no bootstrap for the haptic map");
    return;
  }
  if (result.law == "comparison") return;  // maxima: nothing to resample
  const std::vector<double>& x = result.fit.x;
  const std::vector<double>& y = result.fit.y;
  const bool direction = result.law == "direction";
  result.bootstrap = case_bootstrap(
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

}  // namespace pushlab
