// The CSV and JSON files of `pushlab fit` (docs/cli.md).

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "fit.h"
#include "pushlab/io/csv_writer.h"

namespace pushlab {
namespace {

// NaN (undefined, e.g. R^2 of constant data) is null, never a number.
nlohmann::json number(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}
nlohmann::json number(const std::optional<double>& value) {
  return value ? number(*value) : nlohmann::json(nullptr);
}

}  // namespace

std::string fits_csv(const std::vector<FitResult>& fits) {
  CsvWriter w({"law", "x", "y", "param", "value", "se", "ci_low", "ci_high",
               "r2", "resid_sd", "n", "loss"});
  for (const FitResult& f : fits) {
    for (size_t k = 0; k < f.fit.params.size(); ++k) {
      const FitParameter& p = f.fit.params[k];
      w.cell(f.law).cell(f.x).cell(f.y).cell(p.name);
      w.cell(p.value).cell(p.se).cell(p.ci_low).cell(p.ci_high);
      // format_number leaves NaN empty: an undefined R^2 is not a value.
      // The comparison's parameters each have their own n and spread (sd
      // over manipulations, in resid_sd).
      const ManipulationComparison* c =
          f.comparison ? &f.comparison->result : nullptr;
      w.cell(f.fit.r2).cell(c ? c->sd[k] : f.fit.resid_sd);
      w.cell(static_cast<long long>(c ? c->n[k] : f.fit.n)).cell(f.loss);
      w.end_row();
    }
  }
  return w.text();
}

namespace {

nlohmann::json bootstrap_json(const FitResult& f) {
  const BootstrapResult& b = *f.bootstrap;
  nlohmann::json bp = nlohmann::json::object();
  for (size_t k = 0; k < b.params.size(); ++k) {
    bp[f.fit.params[k].name] = {{"se", b.params[k].se},
                                {"ci_low", b.params[k].ci_low},
                                {"ci_high", b.params[k].ci_high}};
  }
  return {{"method", "case resampling, percentile interval"},
          {"resamples", b.resamples},
          {"failed", b.failed},
          {"seed", b.seed},
          {"params", b.params.empty() ? nlohmann::json(nullptr) : bp}};
}

nlohmann::json model_json(const FitResult& f) {
  const DirectionModel& m = *f.model;
  return {
      {"file", m.file},
      {"equation", "3.49"},
      {"law", "delta = S_p / |C1 C2| cos(alpha) (hybrid support model)"},
      {"amplitude_deg", m.amplitude_deg},
      {"phase_deg", m.phase_deg},
      {"contact_distance_mm", m.contact_distance_mm},
      {"distance_mm", m.distance_mm},
      {"amplitude_minus_fitted_deg", m.amplitude_deg - f.fit.params[0].value},
      {"phase_minus_fitted_deg", m.phase_deg - f.fit.params[1].value}};
}

// The comparison law's table, maxima per manipulation and n per parameter.
void add_comparison(const FitResult& f, nlohmann::json& e) {
  const ComparisonData& d = *f.comparison;
  e["table"] = d.table;
  e["uncertainty"] =
      "mean over the table's manipulations (sequences), se = sd / "
      "sqrt(n), t interval with n - 1 dof; none for one manipulation";
  nlohmann::json per = nlohmann::json::array();
  for (const ManipulationMaximum& m : d.result.manipulations) {
    per.push_back({{"sequence", m.sequence},
                   {"line", d.line[static_cast<size_t>(m.push_index)]},
                   {"max_rotation_deg", m.max_rotation_deg},
                   {"position_error_mm", number(m.position_error_mm)},
                   {"mm_per_deg", number(m.mm_per_deg)}});
  }
  e["manipulations"] = per;
  nlohmann::json n = nlohmann::json::object();
  for (size_t k = 0; k < f.fit.params.size(); ++k)
    n[f.fit.params[k].name] = d.result.n[k];
  e["n_per_param"] = n;
}

// One law's entry of fits.json.
nlohmann::json fit_json(const FitResult& f) {
  nlohmann::json e;
  e["law"] = f.law;
  e["x"] = f.x;
  e["y"] = f.y;
  e["loss"] = f.loss;
  if (f.loss == "huber" || f.loss == "cauchy") e["loss_scale"] = f.loss_scale;
  e["by_means"] = f.by_means;
  e["equation"] = equation_text(f);
  e["n"] = f.fit.n;
  e["dof"] = f.fit.dof;
  e["left_out"] = f.left_out;
  e["r2"] = number(f.fit.r2);
  e["resid_sd"] = number(f.fit.resid_sd);
  e["t_quantile"] = f.fit.t_quantile;
  if (f.theta_deg) e["theta_deg"] = *f.theta_deg;
  if (f.distance_mm) e["distance_mm"] = *f.distance_mm;
  nlohmann::json params = nlohmann::json::object();
  std::vector<std::string> order;
  for (const FitParameter& p : f.fit.params) {
    const ColumnSymbol symbol = param_symbol(f, order.size());
    params[p.name] = {{"value", p.value},        {"se", p.se},
                      {"ci_low", p.ci_low},      {"ci_high", p.ci_high},
                      {"symbol", symbol.symbol}, {"unit", symbol.unit}};
    order.push_back(p.name);
  }
  e["params"] = params;
  e["param_order"] = order;
  nlohmann::json cov = nlohmann::json::array();
  for (long r = 0; r < f.fit.covariance.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (long c = 0; c < f.fit.covariance.cols(); ++c)
      row.push_back(f.fit.covariance(r, c));
    cov.push_back(row);
  }
  e["covariance"] = cov;
  nlohmann::json derived = nlohmann::json::object();
  for (const DerivedQuantity& d : f.derived) {
    derived[d.name] = {
        {"value", d.value},           {"se", d.se},
        {"ci_low", number(d.ci_low)}, {"ci_high", number(d.ci_high)},
        {"symbol", d.symbol},         {"unit", d.unit},
        {"equation", d.equation}};
  }
  if (!f.derived.empty()) e["derived"] = derived;
  if (f.bootstrap) e["bootstrap"] = bootstrap_json(f);
  if (f.model) e["model"] = model_json(f);
  if (f.comparison) add_comparison(f, e);
  if (!f.notes.empty()) e["notes"] = f.notes;
  return e;
}

}  // namespace

std::string fits_json(const std::vector<FitResult>& fits,
                      const std::vector<std::string>& skipped,
                      const FitContext& context) {
  nlohmann::json j;
  j["session"] = context.session;
  j["input"] = context.input;
  j["interval"] = "95 %";
  nlohmann::json list = nlohmann::json::array();
  for (const FitResult& f : fits) list.push_back(fit_json(f));
  j["fits"] = list;
  j["skipped"] = skipped;
  return j.dump(2) + "\n";
}

}  // namespace pushlab
