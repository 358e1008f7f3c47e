// The model YAML of `pushlab model`: every key checked for presence, type
// and range; an unknown key is an error too (a typo must not silently
// leave a default in place).

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>

#include "pushlab/io/csv_reader.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/yaml_error.h"
#include "pushlab/io/yaml_reader.h"
#include "pushlab/models/push_support_model.h"

namespace pushlab {
namespace {

class ModelParser : public YamlReader {
 public:
  explicit ModelParser(std::string file) : YamlReader(std::move(file)) {}

  // A mapping whose keys are all in `allowed`.
  void mapping(const YAML::Node& node, const std::string& key,
               const std::set<std::string>& allowed) const {
    if (!node.IsMap()) fail(key, node, "expected a mapping");
    for (const auto& entry : node) {
      const std::string name =
          entry.first.IsScalar() ? entry.first.Scalar() : "?";
      if (!allowed.count(name)) {
        fail(key.empty() ? name : key + "." + name, entry.first,
             fmt::format("unknown key; expected {}", fmt::join(allowed, ", ")));
      }
    }
  }

  double in_range(const YAML::Node& node, const std::string& key, double lo,
                  double hi) const {
    const double v = number(node, key);
    if (v < lo || v > hi)
      fail(key, node,
           fmt::format("expected a value in [{:g}, {:g}], got {}", lo, hi, v));
    return v;
  }

  std::array<double, 2> pair(const YAML::Node& node,
                             const std::string& key) const {
    if (!node.IsSequence() || node.size() != 2)
      fail(key, node, "expected a list of two numbers [a, b]");
    return {number(node[0], key + "[0]"), number(node[1], key + "[1]")};
  }

  PushSupportInput parse(const YAML::Node& root) const {
    if (!root.IsMap())
      throw_in_file(file(), "expected a YAML mapping of the model's inputs");
    mapping(root, "",
            {"contacts", "stiffness", "push", "single_support",
             "contact_errors", "grasp_forces_n"});
    PushSupportInput in;
    const YAML::Node c = required(root, "contacts", "contacts");
    mapping(c, "contacts", {"push_mm", "fixed_mm", "spring_mm"});
    in.push_mm =
        pair(required(c, "push_mm", "contacts.push_mm"), "contacts.push_mm");
    in.fixed_mm =
        pair(required(c, "fixed_mm", "contacts.fixed_mm"), "contacts.fixed_mm");
    in.spring_mm = pair(required(c, "spring_mm", "contacts.spring_mm"),
                        "contacts.spring_mm");
    // Every model divides by |C1 C2|.
    if (in.push_mm == in.fixed_mm)
      fail("contacts.push_mm", c["push_mm"],
           "coincides with contacts.fixed_mm: the push and fixed support "
           "contacts must differ");

    const YAML::Node k = required(root, "stiffness", "stiffness");
    mapping(k, "stiffness", {"spring_n_per_mm", "fixed_y_n_per_mm"});
    in.spring_n_per_mm =
        positive(required(k, "spring_n_per_mm", "stiffness.spring_n_per_mm"),
                 "stiffness.spring_n_per_mm");
    in.fixed_y_n_per_mm =
        positive(required(k, "fixed_y_n_per_mm", "stiffness.fixed_y_n_per_mm"),
                 "stiffness.fixed_y_n_per_mm");

    const YAML::Node p = required(root, "push", "push");
    mapping(p, "push", {"alpha_deg", "distance_mm"});
    in.alpha_deg = in_range(required(p, "alpha_deg", "push.alpha_deg"),
                            "push.alpha_deg", -180, 180);
    in.distance_mm = in_range(required(p, "distance_mm", "push.distance_mm"),
                              "push.distance_mm", 0, 1e6);

    if (const YAML::Node s = root["single_support"]) {
      const std::string base = "single_support.";
      mapping(s, "single_support",
              {"theta_deg", "support_normal_n_per_mm",
               "support_tangent_n_per_mm", "contact_normal_n_per_mm",
               "rolling_friction", "deformation_n_mm_per_rad"});
      auto get = [&](const char* name) {
        return required(s, name, base + name);
      };
      SingleSupportInput v;
      v.theta_deg = in_range(get("theta_deg"), base + "theta_deg", -180, 180);
      v.support_normal_n_per_mm = positive(get("support_normal_n_per_mm"),
                                           base + "support_normal_n_per_mm");
      v.support_tangent_n_per_mm = positive(get("support_tangent_n_per_mm"),
                                            base + "support_tangent_n_per_mm");
      v.contact_normal_n_per_mm = positive(get("contact_normal_n_per_mm"),
                                           base + "contact_normal_n_per_mm");
      v.rolling_friction =
          positive(get("rolling_friction"), base + "rolling_friction");
      v.deformation_n_mm_per_rad = positive(get("deformation_n_mm_per_rad"),
                                            base + "deformation_n_mm_per_rad");
      in.single_support = v;
    }
    if (const YAML::Node e = root["contact_errors"]) {
      mapping(e, "contact_errors", {"push_mm", "fixed_y_mm"});
      ContactErrors v;
      v.push_mm = pair(required(e, "push_mm", "contact_errors.push_mm"),
                       "contact_errors.push_mm");
      v.fixed_y_mm =
          number(required(e, "fixed_y_mm", "contact_errors.fixed_y_mm"),
                 "contact_errors.fixed_y_mm");
      in.errors = v;
    }
    if (const YAML::Node f = root["grasp_forces_n"]) {
      mapping(f, "grasp_forces_n", {"push", "fixed", "spring"});
      std::array<double, 3> v{};
      const char* names[3] = {"push", "fixed", "spring"};
      for (int i = 0; i < 3; ++i) {
        const std::string key = std::string("grasp_forces_n.") + names[i];
        v[i] = positive(required(f, names[i], key), key);  // f_di > 0 (2.2)
      }
      in.grasp_forces_n = v;
    }
    return in;
  }
};

}  // namespace

PushSupportInput read_push_support_input(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw_in_file(path, "cannot open the model file");
  } catch (const YAML::ParserException& e) {
    throw_at_line(path, e.mark.line + 1, yaml_syntax_message(e));
  } catch (const YAML::Exception& e) {
    throw_in_file(path, fmt::format("cannot read YAML: {}", e.msg));
  }
  try {
    return ModelParser(path).parse(root);
  } catch (const YAML::Exception& e) {
    throw_in_file(path, fmt::format("cannot read YAML: {}", e.msg));
  }
}

const char* model_yaml_help() {
  return R"(MODEL.yaml (lengths mm, angles deg, stiffnesses N/mm, forces N):
  contacts:                     # (a_i, b_i) in the object frame C_O (Fig. 3.5)
    push_mm:   [a1, b1]         # C1, push finger
    fixed_mm:  [a2, b2]         # C2, fixed support finger (the pivot)
    spring_mm: [a3, b3]         # C3, spring support finger
  stiffness:
    spring_n_per_mm: Ks         # K_s of the spring support (3.35), > 0
    fixed_y_n_per_mm: K2y       # K_2^y of the fixed support (3.41), > 0
  push:
    alpha_deg: a                # push angle to x_1 (3.29), [-180, 180]
    distance_mm: Sp             # push distance S_p, >= 0
  single_support:               # optional: Eqs. 3.23-3.28
    theta_deg: t                # push angle to x_W (3.21), [-180, 180]
    support_normal_n_per_mm: .  # K_s^n, > 0
    support_tangent_n_per_mm: . # K_s^t, > 0
    contact_normal_n_per_mm: .  # K_d^n, > 0
    rolling_friction: .         # C_rr (dimensionless, 3.25), > 0
    deformation_n_mm_per_rad: . # C_d (3.26), > 0
  contact_errors:               # optional: Eqs. 3.57-3.65
    push_mm: [s1x, s1y]         # sigma_1 of the push finger
    fixed_y_mm: s2y             # sigma_2^y of the fixed support
  grasp_forces_n:               # optional: Eq. 2.2, each > 0
    push: fd1
    fixed: fd2
    spring: fd3
Unknown keys are errors. L of Eqs. 3.27-3.28 is |C1 C2|; signs follow the
thesis's frames (Eqs. 3.19, 3.32); K_sys (3.50) is delta(3.49) / (delta/f1 of
3.45). Prints every prediction with its equation number; -o writes
model.csv (name,equation,value,unit; empty value: undefined for these
contacts), model.json and provenance.json.)";
}

}  // namespace pushlab
