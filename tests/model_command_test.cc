// pushlab model (issue 5, docs/methods.md 4): every equation's value computed
// here by hand from the thesis's printed formula, bad model files as exit-2
// errors naming the file and key, undefined quantities left empty.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "pushlab/io/csv_reader.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

using test::q;

constexpr double kDeg = 180.0 / M_PI;

const char* kModel = R"(contacts:
  push_mm: [10, -40]
  fixed_mm: [0, 40]
  spring_mm: [30, -40]
stiffness:
  spring_n_per_mm: 1
  fixed_y_n_per_mm: 2
push:
  alpha_deg: 30
  distance_mm: 8
single_support:
  theta_deg: 30
  support_normal_n_per_mm: 2
  support_tangent_n_per_mm: 1
  contact_normal_n_per_mm: 2
  rolling_friction: 0.1
  deformation_n_mm_per_rad: 1000
contact_errors:
  push_mm: [0.3, 0.4]
  fixed_y_mm: 0.2
grasp_forces_n: {push: 1, fixed: 2, spring: 1}
)";

test::RunResult model(const fs::path& yaml, const fs::path& out) {
  return test::run(test::pushlab() + " model " + q(yaml) + " -o " + q(out));
}

struct Row {
  std::string equation, value, unit;
};

std::map<std::string, Row> model_csv(const fs::path& out) {
  const CsvTable t = read_csv((out / "model.csv").string());
  EXPECT_EQ(t.header,
            (std::vector<std::string>{"name", "equation", "value", "unit"}));
  std::map<std::string, Row> m;
  for (const auto& r : t.rows) m[r[0]] = {r[1], r[2], r[3]};
  return m;
}

// value of `name`, which must carry equation `eq`.
double value(std::map<std::string, Row>& m, const std::string& name,
             const std::string& eq) {
  EXPECT_TRUE(m.count(name)) << name;
  EXPECT_EQ(m[name].equation, eq) << name;
  return m[name].value.empty() ? NAN : std::stod(m[name].value);
}

void expect_rel(double got, double want, const char* what) {
  EXPECT_NEAR(got, want, 1e-7 * std::max(1.0, std::fabs(want))) << what;
}

TEST(ModelCommand, EveryEquationMatchesItsHandComputedValue) {
  const fs::path dir = test::fresh_dir("model-values");
  test::write_text(dir / "m.yaml", kModel);
  const auto r = model(dir / "m.yaml", dir / "out");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto m = model_csv(dir / "out");

  const double a1 = 10, b1 = -40, a2 = 0, b2 = 40, a3 = 30, b3 = -40;
  const double ks = 1, k2 = 2, sp = 8;
  const double al = 30 / kDeg, sa = std::sin(al), ca = std::cos(al);
  const double l12 = std::sqrt((a2 - a1) * (a2 - a1) + (b2 - b1) * (b2 - b1));

  // Single support, as printed: K_s^n K_d^n / (K_s^n + K_d^n) = 1.
  const double th = 30 / kDeg, ksn = 2, kst = 1, kdn = 2, crr = 0.1, cd = 1000;
  const double kc = ksn * kdn / (ksn + kdn);
  expect_rel(value(m, "single_support.push_force_normal_n", "3.23"),
             -kc * sp * std::sin(th), "3.23");
  expect_rel(value(m, "single_support.push_force_tangent_rolled_n", "3.25"),
             -kc * crr * sp * std::sin(th), "3.25");
  expect_rel(value(m, "single_support.push_force_tangent_unrolled_n", "3.27"),
             -kst * cd / (l12 * l12 * kst + cd) * sp * std::cos(th), "3.27");
  const double dc = std::atan(1 / kdn * kst / ksn * cd / crr * (ksn + kdn) /
                              (l12 * l12 * kst + cd));
  expect_rel(value(m, "single_support.critical_angle_deg", "3.28"), dc * kDeg,
             "3.28");
  // delta_c is where the rolled and unrolled tangential forces are equal.
  EXPECT_NEAR(kc * crr * std::sin(dc),
              kst * cd / (l12 * l12 * kst + cd) * std::cos(dc), 1e-12);

  // Hybrid support.
  const double ratio = (a2 - a3) / (a1 * sa - b1 * ca - a2 * sa + b2 * ca);
  expect_rel(value(m, "hybrid.f1_over_f3", "3.34"), ratio, "3.34");
  const double a12 = a1 - a2, b12 = b1 - b2, a32 = a3 - a2;
  const double per_f3 =
      sa / (a32 * k2) *
      ((a2 - a3) / (a12 * sa - b12 * ca) - (k2 - ks) / (sa * ks));
  const double per_f1 = sa / (a32 * k2) + (a12 * sa - b12 * ca) * (k2 - ks) /
                                              (a32 * a32 * k2 * ks);
  expect_rel(value(m, "hybrid.delta_per_f3_deg_per_n", "3.44"), per_f3 * kDeg,
             "3.44");
  expect_rel(value(m, "hybrid.delta_per_f1_deg_per_n", "3.45"), per_f1 * kDeg,
             "3.45");
  const double delta = ca / l12 * sp;
  expect_rel(value(m, "hybrid.delta_from_sp_deg", "3.49"), delta * kDeg,
             "3.49");
  expect_rel(value(m, "hybrid.direction_amplitude_deg", "3.49"),
             sp / l12 * kDeg, "A");
  EXPECT_EQ(value(m, "hybrid.direction_phase_deg", "3.49"), 0.0);
  // f1 = K_sys S_p with f1 = delta(3.49) / (delta/f1 of 3.45).
  const double f1 = delta / per_f1;
  expect_rel(value(m, "hybrid.k_sys_n_per_mm", "3.50"), f1 / sp, "3.50");
  expect_rel(value(m, "hybrid.f1_n", "3.51"), f1, "3.51");
  const double f3 = f1 / ratio;
  expect_rel(value(m, "hybrid.f3_n", "3.34"), f3, "f3");
  // 3.44 and 3.45 give back the delta of 3.49.
  expect_rel(value(m, "hybrid.delta_from_f3_deg", "3.44"), delta * kDeg,
             "3.44 f3");
  expect_rel(value(m, "hybrid.delta_from_f1_deg", "3.45"), delta * kDeg,
             "3.45 f1");
  const double spring_disp = -f3 / ks, fixed_disp = -(sa * f1 + f3) / k2;
  expect_rel(value(m, "hybrid.spring_disp_y_mm", "3.35"), spring_disp, "3.35");
  expect_rel(value(m, "hybrid.fixed_disp_y_mm", "3.41"), fixed_disp, "3.41");
  // Eq. 3.40 holds for the chain: dS^y = (a3 - a2) delta + S_2^y.
  EXPECT_NEAR(spring_disp, a32 * delta + fixed_disp, 1e-12);

  // Error transfer: sqrt(0.3^2 + (0.4 + 0.2)^2) / |C1 C2|.
  const double rot = std::sqrt(0.09 + 0.36) / l12;
  expect_rel(value(m, "error_transfer.rotation_deg", "3.65"), rot * kDeg,
             "3.65");
  expect_rel(value(m, "error_transfer.spring_dx_mm", "3.65"), (b2 - b3) * rot,
             "C3 x");
  expect_rel(value(m, "error_transfer.spring_dy_mm", "3.65"), -(a2 - a3) * rot,
             "C3 y");
  expect_rel(value(m, "error_transfer.object_dx_mm", "3.65"), b2 * rot, "O x");
  expect_rel(value(m, "error_transfer.object_dy_mm", "3.65"), 0.0, "O y");
  expect_rel(value(m, "error_transfer.translation_dy_mm", "3.58"), 0.2, "3.58");
  expect_rel(value(m, "error_transfer.object_total_dy_mm", "3.57"), 0.2,
             "3.57");

  // Virtual frame: centroid, and weighted by f_d = (1, 2, 1).
  expect_rel(value(m, "virtual_frame.centre_x_mm", "2.1"), 40.0 / 3, "2.1 x");
  expect_rel(value(m, "virtual_frame.centre_y_mm", "2.1"), -40.0 / 3, "2.1 y");
  expect_rel(value(m, "virtual_frame.weighted_x_mm", "2.2"), 10.0, "2.2 x");
  expect_rel(value(m, "virtual_frame.weighted_y_mm", "2.2"), 0.0, "2.2 y");

  // Enhanced: S_O2 = [b2, -a2] delta = [40 delta, 0].
  const double so2x = 40 * delta;
  expect_rel(value(m, "enhanced.s_o2_x_mm", "3.61"), so2x, "3.61");
  expect_rel(value(m, "enhanced.fixed_motion_x_mm", "3.67"), -so2x, "3.67");
  expect_rel(value(m, "enhanced.fixed_motion_y_mm", "3.67"), 0.0, "3.67 y");
  const double px = sp * ca - so2x, py = sp * sa;
  expect_rel(value(m, "enhanced.push_x_mm", "3.68"), px, "3.68 x");
  expect_rel(value(m, "enhanced.push_y_mm", "3.68"), py, "3.68 y");
  expect_rel(value(m, "enhanced.push_length_mm", "3.68"), std::hypot(px, py),
             "|P1'|");
  expect_rel(value(m, "enhanced.push_angle_deg", "3.68"),
             std::atan2(py, px) * kDeg, "P1' angle");

  // Printed with the equation numbers; model.json holds the same values.
  for (const char* eq : {"(3.23)", "(3.25)", "(3.27)", "(3.28)", "(3.34)",
                         "(3.44)", "(3.45)", "(3.49)", "(3.50)", "(3.51)",
                         "(3.65)", "( 2.1)", "( 2.2)", "(3.67)", "(3.68)"})
    EXPECT_NE(r.output.find(eq), std::string::npos) << eq;
  const auto j =
      nlohmann::json::parse(test::read_text(dir / "out" / "model.json"));
  EXPECT_NEAR(j["models"]["hybrid"]["f1_over_f3"]["value"].get<double>(), ratio,
              1e-12);
  EXPECT_EQ(j["models"]["hybrid"]["f1_over_f3"]["equation"], "3.34");
  EXPECT_TRUE(fs::exists(dir / "out" / "provenance.json"));
  // Deterministic bytes.
  ASSERT_EQ(model(dir / "m.yaml", dir / "again").exit_code, 0);
  EXPECT_EQ(test::read_text(dir / "out" / "model.csv"),
            test::read_text(dir / "again" / "model.csv"));
}

TEST(ModelCommand, UndefinedQuantitiesAreEmptyAndOptionalSectionsLeftOut) {
  const fs::path dir = test::fresh_dir("model-undefined");
  // The push line through C2 (a1 = a2, alpha = 90): f1/f3 is undefined.
  test::write_text(dir / "m.yaml",
                   "contacts: {push_mm: [0, -45], fixed_mm: [0, 45], "
                   "spring_mm: [40, -45]}\n"
                   "stiffness: {spring_n_per_mm: 0.5, fixed_y_n_per_mm: 2}\n"
                   "push: {alpha_deg: 90, distance_mm: 8}\n");
  const auto r = model(dir / "m.yaml", dir / "out");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto m = model_csv(dir / "out");
  EXPECT_EQ(m["hybrid.f1_over_f3"].value, "");
  EXPECT_EQ(m["hybrid.delta_per_f3_deg_per_n"].value, "");
  EXPECT_NE(r.output.find("passes through the fixed support"),
            std::string::npos)
      << r.output;
  // |C1 C2| = 90: A = 8 / 90 rad.
  EXPECT_NEAR(std::stod(m["hybrid.direction_amplitude_deg"].value),
              8.0 / 90 * kDeg, 1e-7);
  EXPECT_FALSE(m.count("single_support.push_force_normal_n"));
  EXPECT_FALSE(m.count("error_transfer.rotation_deg"));
  EXPECT_FALSE(m.count("virtual_frame.weighted_x_mm"));
  EXPECT_TRUE(m.count("virtual_frame.centre_x_mm"));
}

TEST(ModelCommand, BadModelFilesAreExit2NamingFileAndKey) {
  const fs::path dir = test::fresh_dir("model-bad");
  const std::string good = kModel;
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  struct Case {
    std::string name, text, key, message;
  };
  const std::vector<Case> cases{
      {"missing", replace("  fixed_y_n_per_mm: 2\n", ""),
       "stiffness.fixed_y_n_per_mm", "required key is missing"},
      {"type", replace("alpha_deg: 30", "alpha_deg: steep"), "push.alpha_deg",
       "expected a finite number"},
      {"range", replace("spring_n_per_mm: 1", "spring_n_per_mm: -1"),
       "stiffness.spring_n_per_mm", "expected > 0"},
      {"angle", replace("alpha_deg: 30", "alpha_deg: 270"), "push.alpha_deg",
       "expected a value in [-180, 180]"},
      {"pair", replace("push_mm: [10, -40]", "push_mm: [10, -40, 3]"),
       "contacts.push_mm", "expected a list of two numbers"},
      {"unknown", replace("push:\n", "pussh:\n"), "pussh", "unknown key"},
      {"same", replace("push_mm: [10, -40]", "push_mm: [0, 40]"),
       "contacts.push_mm", "coincides with contacts.fixed_mm"},
      {"friction", replace("rolling_friction: 0.1", "rolling_friction: 0"),
       "single_support.rolling_friction", "expected > 0"},
      {"section",
       replace("grasp_forces_n: {push: 1, fixed: 2, spring: 1}",
               "grasp_forces_n: 3"),
       "grasp_forces_n", "expected a mapping"},
      {"syntax", "contacts: [1, 2\n", ":", "YAML syntax error"},
      {"not-a-map", "- 1\n- 2\n", "", "expected a YAML mapping"},
  };
  for (const Case& c : cases) {
    const fs::path yaml = dir / (c.name + ".yaml");
    test::write_text(yaml, c.text);
    const auto r = model(yaml, dir / ("out-" + c.name));
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.output;
    EXPECT_NE(r.output.find(yaml.string()), std::string::npos)
        << c.name << ": " << r.output;
    if (!c.key.empty() && c.key != ":") {
      EXPECT_NE(r.output.find("key '" + c.key + "'"), std::string::npos)
          << c.name << ": " << r.output;
    }
    EXPECT_NE(r.output.find(c.message), std::string::npos)
        << c.name << ": " << r.output;
    EXPECT_FALSE(fs::exists(dir / ("out-" + c.name) / "model.csv")) << c.name;
  }
  const auto r = model(dir / "does-not-exist.yaml", dir / "out-none");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("does-not-exist.yaml"), std::string::npos);
}

}  // namespace
}  // namespace pushlab
