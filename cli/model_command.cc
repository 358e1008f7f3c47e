// pushlab model MODEL.yaml [-o OUT]: the analytic calculator of chapter 3
// (docs/methods.md 4). Prints the predictions of the single support, hybrid
// support, error-transfer, virtual-frame and enhanced models, each with its
// equation number; with -o also OUT/model.json and OUT/model.csv.

#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>

#include "command.h"
#include "pushlab/io/csv_writer.h"
#include "pushlab/io/output_dir.h"
#include "pushlab/io/provenance.h"
#include "pushlab/models/push_support_model.h"

namespace pushlab {
namespace {

struct ModelArgs {
  std::string model, out;
  CommonOptions common;
};

const char* model_title(const std::string& model) {
  if (model == "single_support") return "single support model (3.3)";
  if (model == "hybrid") return "hybrid support model (3.4)";
  if (model == "error_transfer") return "error transfer (3.4.4)";
  if (model == "virtual_frame") return "virtual frame (2.3.2)";
  return "enhanced model (3.5)";
}

nlohmann::json number(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json input_json(const PushSupportInput& in) {
  nlohmann::json j;
  j["contacts"] = {{"push_mm", in.push_mm},
                   {"fixed_mm", in.fixed_mm},
                   {"spring_mm", in.spring_mm}};
  j["stiffness"] = {{"spring_n_per_mm", in.spring_n_per_mm},
                    {"fixed_y_n_per_mm", in.fixed_y_n_per_mm}};
  j["push"] = {{"alpha_deg", in.alpha_deg}, {"distance_mm", in.distance_mm}};
  if (in.single_support) {
    const SingleSupportInput& s = *in.single_support;
    j["single_support"] = {
        {"theta_deg", s.theta_deg},
        {"support_normal_n_per_mm", s.support_normal_n_per_mm},
        {"support_tangent_n_per_mm", s.support_tangent_n_per_mm},
        {"contact_normal_n_per_mm", s.contact_normal_n_per_mm},
        {"rolling_friction", s.rolling_friction},
        {"deformation_n_mm_per_rad", s.deformation_n_mm_per_rad}};
  }
  if (in.errors)
    j["contact_errors"] = {{"push_mm", in.errors->push_mm},
                           {"fixed_y_mm", in.errors->fixed_y_mm}};
  if (in.grasp_forces_n)
    j["grasp_forces_n"] = {{"push", (*in.grasp_forces_n)[0]},
                           {"fixed", (*in.grasp_forces_n)[1]},
                           {"spring", (*in.grasp_forces_n)[2]}};
  return j;
}

std::string model_csv(const PushSupportPrediction& p) {
  CsvWriter w({"name", "equation", "value", "unit"});
  for (const ModelQuantity& q : p.quantities) {
    w.cell(q.model + "." + q.name).cell(q.equation).cell(q.value).cell(q.unit);
    w.end_row();
  }
  return w.text();
}

std::string model_json(const std::string& file, const PushSupportInput& in,
                       const PushSupportPrediction& p) {
  nlohmann::json j;
  j["input"] = file;
  j["units"] = "lengths mm, angles deg, stiffnesses N/mm, forces N";
  j["inputs"] = input_json(in);
  nlohmann::json models = nlohmann::json::object();
  for (const ModelQuantity& q : p.quantities) {
    models[q.model][q.name] = {{"equation", q.equation},
                               {"value", number(q.value)},
                               {"unit", q.unit},
                               {"formula", q.description}};
  }
  j["models"] = models;
  j["notes"] = p.notes;
  return j.dump(2) + "\n";
}

void print_prediction(const PushSupportPrediction& p) {
  std::string model;
  for (const ModelQuantity& q : p.quantities) {
    if (q.model != model) {
      model = q.model;
      fmt::print("{}\n", model_title(model));
    }
    fmt::print("  ({:>4}) {:<34} {:>13} {}\n", q.equation, q.name,
               q.value ? fmt::format("{:.6g}", *q.value) : "undefined",
               q.unit == "1" ? "" : q.unit);
  }
  for (const std::string& n : p.notes) fmt::print("note: {}\n", n);
}

int run_model(const ModelArgs& a) {
  Provenance provenance("model", command_line());
  const PushSupportInput in = read_push_support_input(a.model);
  const PushSupportPrediction p = predict_push_support(in);
  if (!a.common.quiet) print_prediction(p);
  if (a.out.empty()) return 0;
  provenance.add_input(a.model);
  OutputDir out(a.out);
  out.write_text("model.csv", model_csv(p));
  out.write_text("model.json", model_json(a.model, in, p));
  out.write_text("provenance.json", provenance.dump());
  out.commit();
  if (!a.common.quiet) fmt::print("-> {}\n", out.dir().string());
  return 0;
}

}  // namespace

std::function<int()> setup_model_command(CLI::App& sub) {
  auto a = std::make_shared<ModelArgs>();
  sub.add_option("model", a->model, "Model YAML (format below)")
      ->required()
      ->type_name("MODEL.yaml");
  sub.add_option("-o,--out", a->out,
                 "Also write OUT/model.json and OUT/model.csv "
                 "(name,equation,value,unit)");
  add_common_options(sub, a->common);
  sub.footer(model_yaml_help());
  return [a] { return run_model(*a); };
}

}  // namespace pushlab
