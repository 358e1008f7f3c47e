#include "pushlab/learn/simulator_json.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pushlab/io/input_error.h"

namespace pushlab {
namespace {

using nlohmann::json;

constexpr const char* kFormat = "pushlab-simulator";

json vec3(const Eigen::Vector3d& v) { return json::array({v[0], v[1], v[2]}); }
json vec3(const Vec3& v) { return json::array({v[0], v[1], v[2]}); }

// Reads keys of a parsed document with messages naming "a.b[2].c".
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  const json& at(const json& parent, const std::string& path,
                 const std::string& key) const {
    const std::string full = path.empty() ? key : path + "." + key;
    if (!parent.is_object()) throw_at_key(file_, path, "expected an object");
    const auto it = parent.find(key);
    if (it == parent.end()) throw_at_key(file_, full, "missing");
    return *it;
  }
  double number(const json& v, const std::string& path) const {
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      throw_at_key(file_, path, "expected a finite number");
    return v.get<double>();
  }
  double number(const json& parent, const std::string& path,
                const std::string& key) const {
    return number(at(parent, path, key), join(path, key));
  }
  std::vector<double> numbers(const json& v, const std::string& path,
                              long size = -1) const {
    if (!v.is_array())
      throw_at_key(file_, path, "expected an array of numbers");
    if (size >= 0 && static_cast<long>(v.size()) != size)
      throw_at_key(file_, path,
                   fmt::format("expected {} numbers, got {}", size, v.size()));
    std::vector<double> out;
    for (size_t i = 0; i < v.size(); ++i)
      out.push_back(number(v[i], fmt::format("{}[{}]", path, i)));
    return out;
  }
  Eigen::Vector3d vector3(const json& parent, const std::string& path,
                          const std::string& key) const {
    const auto v = numbers(at(parent, path, key), join(path, key), 3);
    return {v[0], v[1], v[2]};
  }
  [[noreturn]] void fail(const std::string& key,
                         const std::string& what) const {
    throw_at_key(file_, key, what);
  }
  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

 private:
  std::string file_;
};

}  // namespace

std::string simulator_json(const Simulator& s, const std::string& training) {
  json doc;
  doc["format"] = kFormat;
  doc["version"] = 1;
  doc["inputs"] = json::array({"theta_deg", "alpha_deg", "distance_mm"});
  doc["input_mean"] = vec3(s.input_mean);
  doc["input_sd"] = vec3(s.input_sd);
  doc["kernel"] =
      "phi_i(z) = exp(-|z - c_i|^2 / (2 sigma^2)), z = (x - input_mean) / "
      "input_sd; output = sum_i weights_i phi_i(z)";
  doc["visual_target"] = {{"manipulation", s.rewards.manipulation},
                          {"axis", vec3(s.rewards.axis)},
                          {"pk_ref", vec3(s.rewards.pk_ref)},
                          {"pk_weights", vec3(s.rewards.pk_weights)}};
  json nets = json::array();
  for (int n = 0; n < kSimulatorNetworks; ++n) {
    const Rbfn& r = s.networks[n];
    json centres = json::array();
    for (Eigen::Index i = 0; i < r.kernels(); ++i)
      centres.push_back(json::array({r.cx[i], r.cy[i], r.cz[i]}));
    json weights = json::array();
    for (Eigen::Index i = 0; i < r.kernels(); ++i)
      weights.push_back(r.weights[i]);
    nets.push_back({{"name", network_name(n)},
                    {"units", network_units(n)},
                    {"sigma", r.sigma},
                    {"centres", centres},
                    {"weights", weights}});
  }
  doc["networks"] = nets;
  doc["pk4_distribution"] = {{"mean", s.pk4_mean}, {"sd", s.pk4_sd}};
  if (!training.empty()) doc["training"] = json::parse(training);
  return doc.dump(1) + "\n";
}

Simulator parse_simulator(const std::string& text, const std::string& file) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    throw_in_file(file, fmt::format("not valid JSON (byte {}): expected a "
                                    "simulator.json of pushlab simulate train",
                                    e.byte));
  } catch (const json::out_of_range& e) {
    // A number beyond a double's range ("number overflow parsing '1e400'").
    const std::string what = e.what();
    throw_in_file(file, fmt::format("not valid JSON: {}; expected a "
                                    "simulator.json of pushlab simulate train",
                                    what.substr(what.find(']') + 2)));
  }
  const Reader r(file);
  if (!doc.is_object()) r.fail("(top level)", "expected a JSON object");
  const json& format = r.at(doc, "", "format");
  if (!format.is_string() || format.get<std::string>() != kFormat)
    r.fail("format", fmt::format("expected \"{}\"", kFormat));
  Simulator s;
  s.input_mean = r.vector3(doc, "", "input_mean");
  s.input_sd = r.vector3(doc, "", "input_sd");
  for (int j = 0; j < 3; ++j)
    if (!(s.input_sd[j] > 0))
      r.fail(fmt::format("input_sd[{}]", j), "expected > 0");

  const json& target = r.at(doc, "", "visual_target");
  const json& manip = r.at(target, "visual_target", "manipulation");
  if (!manip.is_string())
    r.fail("visual_target.manipulation", "expected a string");
  s.rewards.manipulation = manip.get<std::string>();
  const Eigen::Vector3d axis = r.vector3(target, "visual_target", "axis");
  const Eigen::Vector3d ref = r.vector3(target, "visual_target", "pk_ref");
  const Eigen::Vector3d w = r.vector3(target, "visual_target", "pk_weights");
  for (int j = 0; j < 3; ++j) {
    s.rewards.axis[j] = axis[j];
    s.rewards.pk_ref[j] = ref[j];
    s.rewards.pk_weights[j] = w[j];
    if (!(w[j] > 0))
      r.fail(fmt::format("visual_target.pk_weights[{}]", j), "expected > 0");
  }

  const json& nets = r.at(doc, "", "networks");
  if (!nets.is_array() || nets.size() != kSimulatorNetworks)
    r.fail("networks",
           "expected an array of 4 networks (visual, pk1, pk2, pk4)");
  for (int n = 0; n < kSimulatorNetworks; ++n) {
    const std::string path = fmt::format("networks[{}]", n);
    const json& net = nets[n];
    const json& name = r.at(net, path, "name");
    if (!name.is_string() || name.get<std::string>() != network_name(n))
      r.fail(path + ".name", fmt::format("expected \"{}\"", network_name(n)));
    Rbfn& rb = s.networks[n];
    rb.sigma = r.number(net, path, "sigma");
    if (!(rb.sigma > 0)) r.fail(path + ".sigma", "expected > 0");
    const json& centres = r.at(net, path, "centres");
    if (!centres.is_array() || centres.empty())
      r.fail(path + ".centres", "expected a non-empty array of [z1, z2, z3]");
    const auto weights =
        r.numbers(r.at(net, path, "weights"), path + ".weights",
                  static_cast<long>(centres.size()));
    const auto k = static_cast<Eigen::Index>(centres.size());
    rb.cx.resize(k);
    rb.cy.resize(k);
    rb.cz.resize(k);
    rb.weights.resize(k);
    for (Eigen::Index i = 0; i < k; ++i) {
      const auto c =
          r.numbers(centres[i], fmt::format("{}.centres[{}]", path, i), 3);
      rb.cx[i] = c[0];
      rb.cy[i] = c[1];
      rb.cz[i] = c[2];
      rb.weights[i] = weights[i];
    }
  }
  const json& pk4 = r.at(doc, "", "pk4_distribution");
  s.pk4_mean = r.number(pk4, "pk4_distribution", "mean");
  s.pk4_sd = r.number(pk4, "pk4_distribution", "sd");
  return s;
}

namespace {

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_in_file(path, "cannot open the simulator file");
  std::ostringstream text;
  text << in.rdbuf();
  if (!in.good() && !in.eof()) throw_in_file(path, "cannot read the file");
  return text.str();
}

}  // namespace

Simulator read_simulator(const std::string& path) {
  return parse_simulator(file_text(path), path);
}

std::array<double, kSimulatorNetworks> read_simulator_residual_sd(
    const std::string& path) {
  // parse_simulator has checked the document as a whole.
  const json doc = json::parse(file_text(path), nullptr, false);
  const Reader r(path);
  const json& mse = r.at(r.at(doc, "", "training"), "training", "mse");
  std::array<double, kSimulatorNetworks> sd{};
  for (int n = 0; n < kSimulatorNetworks; ++n) {
    const std::string key = fmt::format("training.mse.{}", network_name(n));
    const double v =
        r.number(r.at(mse, "training.mse", network_name(n)), key, "mse");
    if (v < 0) r.fail(key + ".mse", "expected >= 0");
    sd[n] = std::sqrt(v);
  }
  return sd;
}

}  // namespace pushlab
