// pushlab fit (issue 5, docs/cli.md): the laws recovered from generated tables,
// the output files and their names, degenerate tables as exit-2 errors,
// missing cells left out and counted, deterministic bytes.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "pushlab/io/csv_reader.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

using test::q;

fs::path synth_table(const std::string& name, const std::string& args) {
  const fs::path dir = test::fresh_dir(name);
  const auto r = test::run(test::pushlab() + " synth " + args +
                           " --table-only -q -o " + q(dir));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return dir / "pushes.csv";
}

test::RunResult fit(const fs::path& table, const fs::path& out,
                    const std::string& args = "") {
  return test::run(test::pushlab() + " fit " + q(table) + " -o " + q(out) +
                   " " + args);
}

// fits.csv as (law, y, param) -> column -> cell.
std::map<std::string, std::map<std::string, std::string>> fits(
    const fs::path& out) {
  const CsvTable t = read_csv((out / "fits.csv").string());
  EXPECT_EQ(t.header, (std::vector<std::string>{
                          "law", "x", "y", "param", "value", "se", "ci_low",
                          "ci_high", "r2", "resid_sd", "n", "loss"}));
  std::map<std::string, std::map<std::string, std::string>> m;
  for (const auto& row : t.rows) {
    auto& e = m[row[0] + "/" + row[2] + "/" + row[3]];
    for (size_t c = 0; c < t.header.size(); ++c) e[t.header[c]] = row[c];
  }
  return m;
}

double num(const std::string& s) { return std::stod(s); }

// A double as a CSV cell that reads back exactly.
std::string exact(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// Ordinary least squares y = a x + b by closed form, with the 95 % t
// intervals for the given t quantile (n - 2 dof).
struct Ols {
  double slope, intercept, se_slope, se_intercept;
};
Ols ols(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = x.size();
  double mx = 0, my = 0;
  for (size_t i = 0; i < x.size(); ++i) mx += x[i] / n, my += y[i] / n;
  double sxy = 0, sxx = 0;
  for (size_t i = 0; i < x.size(); ++i)
    sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
  const double a = sxy / sxx, b = my - a * mx;
  double ssr = 0;
  for (size_t i = 0; i < x.size(); ++i)
    ssr += (y[i] - a * x[i] - b) * (y[i] - a * x[i] - b);
  const double s2 = ssr / (n - 2);
  return {a, b, std::sqrt(s2 / sxx), std::sqrt(s2 * (1 / n + mx * mx / sxx))};
}

// fits.csv's row against the closed form: value, se and the t interval.
void expect_param(std::map<std::string, std::string>& row, double value,
                  double se, double t_quantile, const char* what) {
  EXPECT_NEAR(num(row["value"]), value, 1e-7 * (1 + std::fabs(value))) << what;
  EXPECT_NEAR(num(row["se"]), se, 1e-6 * se) << what;
  EXPECT_NEAR(num(row["ci_low"]), value - t_quantile * se, 1e-6 * (1 + se))
      << what;
  EXPECT_NEAR(num(row["ci_high"]), value + t_quantile * se, 1e-6 * (1 + se))
      << what;
}

TEST(FitCommand, MultiDistanceTableRecoversTheDistanceLaws) {
  const fs::path table = synth_table("fit-md", "multi-distance --seed 3");
  const fs::path out = test::fresh_dir("fit-md-out");
  const auto r = fit(table, out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto m = fits(out);
  // Thesis laws (section 4.4), within 3 %.
  EXPECT_NEAR(num(m["distance/pk1/slope"]["value"]), 3.79, 0.03 * 3.79);
  EXPECT_NEAR(num(m["distance/delta_deg/slope"]["value"]), 0.61, 0.03 * 0.61);
  EXPECT_EQ(m["distance/pk1/slope"]["x"], "distance_mm");
  EXPECT_EQ(m["distance/pk1/slope"]["n"], "21");
  EXPECT_EQ(m["distance/pk1/slope"]["loss"], "l2");
  EXPECT_TRUE(m.count("distance/trans_mm/intercept"));
  // One push angle: the direction law is skipped, saying why.
  EXPECT_FALSE(m.count("direction/delta_deg/amplitude"));
  EXPECT_NE(r.output.find("skipped direction: every push has alpha_deg = 0"),
            std::string::npos)
      << r.output;
  for (const char* png : {"distance_pk1.png", "distance_delta_deg.png",
                          "distance_trans_mm.png", "haptic_map_delta_deg.png"})
    EXPECT_TRUE(fs::exists(out / png)) << png;
  // Deterministic bytes.
  const fs::path again = test::fresh_dir("fit-md-again");
  ASSERT_EQ(fit(table, again).exit_code, 0);
  EXPECT_EQ(test::read_text(out / "fits.csv"),
            test::read_text(again / "fits.csv"));
  EXPECT_EQ(test::read_text(out / "fits.json"),
            test::read_text(again / "fits.json"));

  // Over the per-distance means (as the thesis): 7 points.
  const fs::path means = test::fresh_dir("fit-md-means");
  ASSERT_EQ(fit(table, means, "--law distance --by-means").exit_code, 0);
  auto mm = fits(means);
  EXPECT_EQ(mm["distance/pk1/slope"]["n"], "7");
  EXPECT_NEAR(num(mm["distance/pk1/slope"]["value"]),
              num(m["distance/pk1/slope"]["value"]), 1e-9);  // balanced
}

TEST(FitCommand, HybridDirectionTableRecoversPhaseAndAmplitude) {
  const fs::path table = synth_table("fit-hd", "hybrid-direction --seed 3");
  for (const char* loss : {"l2", "huber"}) {
    const fs::path out = test::fresh_dir(std::string("fit-hd-") + loss);
    const auto r =
        fit(table, out, std::string("--bootstrap 200 --loss ") + loss);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    auto m = fits(out);
    auto& a = m["direction/delta_deg/amplitude"];
    auto& phi = m["direction/delta_deg/phase_deg"];
    EXPECT_NEAR(num(a["value"]), 5.1, 0.03 * 5.1);
    EXPECT_NEAR(num(phi["value"]), 12.6, 1.0);
    EXPECT_EQ(a["x"], "alpha_deg");
    EXPECT_EQ(a["loss"], loss);
    EXPECT_LT(num(phi["ci_low"]), num(phi["value"]));
    EXPECT_GT(num(phi["ci_high"]), num(phi["value"]));
    const auto j = nlohmann::json::parse(test::read_text(out / "fits.json"));
    const auto* direction = &j["fits"][0];
    for (const auto& f : j["fits"])
      if (f["law"] == "direction") direction = &f;
    // best α = φ: fits.json's derived value is fits.csv's φ.
    EXPECT_NEAR(
        (*direction)["derived"]["best_alpha_deg"]["value"].get<double>(),
        num(phi["value"]), 1e-7);
    // |b2 - b1| = P_l / A (A in rad), P_l = 8 mm.
    EXPECT_NEAR(
        (*direction)["derived"]["contact_distance_mm"]["value"].get<double>(),
        8 / (num(a["value"]) * M_PI / 180), 1e-6);
    // Case-resampling bootstrap beside the Ceres covariance: close to it.
    const auto& boot = (*direction)["bootstrap"];
    EXPECT_EQ(boot["resamples"], 200);
    EXPECT_NEAR(boot["params"]["phase_deg"]["se"].get<double>(), num(phi["se"]),
                0.35 * num(phi["se"]));
    EXPECT_NEAR(boot["params"]["amplitude"]["se"].get<double>(), num(a["se"]),
                0.35 * num(a["se"]));
    EXPECT_TRUE(fs::exists(out / "direction_delta_deg.png"));
    // One distance: the distance law is skipped.
    EXPECT_NE(r.output.find("skipped distance: every push has distance_mm = 8"),
              std::string::npos)
        << r.output;
  }
}

// Through synth + extract: the video-tracked delta of a hybrid-direction
// session (push_features_test's, shared: only extract is extra) recovers the
// direction law, phi within 1 deg and A within 3 %.
TEST(FitCommand, ExtractedHybridDirectionSessionRecoversTheDirectionLaw) {
  const fs::path session = test::generated_session(
      "feat-yaw",
      "hybrid-direction --noise 0 --occlusion 0 --duration-scale 0.25 "
      "--pushes 9 --fps 15 --seed 21 --resolution 320x240");
  const fs::path extracted = test::fresh_dir("fit-session-extract");
  const auto e = test::run(test::pushlab() + " extract " + q(session) +
                           " -q -o " + q(extracted));
  ASSERT_EQ(e.exit_code, 0) << e.output;
  const fs::path out = test::fresh_dir("fit-session-out");
  const auto r = fit(extracted / "pushes.csv", out, "--law direction");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto m = fits(out);
  EXPECT_NEAR(num(m["direction/delta_deg/amplitude"]["value"]), 5.1,
              0.03 * 5.1);
  EXPECT_NEAR(num(m["direction/delta_deg/phase_deg"]["value"]), 12.6, 1.0);
  EXPECT_EQ(m["direction/delta_deg/amplitude"]["n"], "9");
}

void write(const fs::path& p, const std::string& text) {
  test::write_text(p, text);
}

// A multi-distance session at the thesis geometry (640x480, the thesis's
// timing, noise, fingers; 5 fps keeps it short) through synth + extract +
// fit recovers the distance laws' pk1 and delta slopes within 3 % of the
// generator's laws (3.79, 0.61) and of the same fit over the session's
// drawn truth. trans_mm inherits the tilt precision through the 20 mm lever
// from tag to object centre: its slope came out 1.000, 1.125 and 1.032 times
// the truth's on seeds 31, 33, 36, so 3 % is not claimed for it; the
// truth's slope must lie in its 95 % interval.
TEST(FitCommand, ExtractedMultiDistanceSessionRecoversTheSlopes) {
  const fs::path session = test::generated_session(
      "fit-multi-distance",
      "multi-distance --noise 1 --duration-scale 1 --fps 5 --seed 31");
  const fs::path extracted = test::fresh_dir("fit-md-session-extract");
  const auto e = test::run(test::pushlab() + " extract " + q(session) +
                           " -q -o " + q(extracted));
  ASSERT_EQ(e.exit_code, 0) << e.output;
  const fs::path out = test::fresh_dir("fit-md-session-out");
  const auto r = fit(extracted / "pushes.csv", out, "--law distance");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto m = fits(out);
  EXPECT_EQ(m["distance/pk1/slope"]["n"], "21");
  // The truth's slopes: ordinary least squares by closed form over the
  // drawn features (truth/pushes.csv, by push_id) at the pushes' P_l.
  const CsvTable pushes = read_csv((extracted / "pushes.csv").string());
  const CsvTable truth = read_csv((session / "truth" / "pushes.csv").string());
  ASSERT_EQ(truth.rows.size(), 21u);
  std::map<std::string, double> distance;
  for (size_t i = 0; i < pushes.rows.size(); ++i)
    distance[pushes.rows[i][pushes.column("push_id")]] =
        num(pushes.rows[i][pushes.column("distance_mm")]);
  auto truth_slope = [&](const std::string& y) {
    std::vector<double> xs, ys;
    for (const auto& row : truth.rows) {
      xs.push_back(distance.at(row[truth.column("push_id")]));
      ys.push_back(num(row[truth.column(y)]));
    }
    double mx = 0, my = 0, sxy = 0, sxx = 0;
    for (size_t i = 0; i < xs.size(); ++i) mx += xs[i], my += ys[i];
    mx /= xs.size();
    my /= ys.size();
    for (size_t i = 0; i < xs.size(); ++i)
      sxy += (xs[i] - mx) * (ys[i] - my), sxx += (xs[i] - mx) * (xs[i] - mx);
    return sxy / sxx;
  };
  const double pk1 = num(m["distance/pk1/slope"]["value"]);
  const double delta = num(m["distance/delta_deg/slope"]["value"]);
  EXPECT_NEAR(pk1, 3.79, 0.03 * 3.79);
  EXPECT_NEAR(delta, 0.61, 0.03 * 0.61);
  EXPECT_NEAR(pk1, truth_slope("pk1"), 0.03 * truth_slope("pk1"));
  EXPECT_NEAR(delta, truth_slope("delta_deg"), 0.03 * truth_slope("delta_deg"));
  const double trans = truth_slope("trans_mm");
  EXPECT_LT(num(m["distance/trans_mm/slope"]["ci_low"]), trans);
  EXPECT_GT(num(m["distance/trans_mm/slope"]["ci_high"]), trans);
}

// A hybrid-distance table (synth --table-only, with spring_pdc as extract
// writes it) recovers the stiffness law the generator draws from,
// PDC = 6.76 x - 7 (lib/synth/motion_model.cc): both in their 95 % intervals.
TEST(FitCommand, HybridDistanceTableRecoversTheStiffnessLaw) {
  const fs::path table = synth_table("fit-stiff", "hybrid-distance --seed 2");
  const CsvTable t = read_csv(table.string());
  EXPECT_EQ(t.header.at(t.require_column("trans_sd_mm") + 1), "spring_pdc");
  const fs::path out = test::fresh_dir("fit-stiff-out");
  const auto r = fit(table, out, "--law stiffness");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto m = fits(out);
  auto& slope = m["stiffness/spring_pdc/slope"];
  auto& intercept = m["stiffness/spring_pdc/intercept"];
  EXPECT_EQ(slope["n"], "21");
  EXPECT_LT(num(slope["ci_low"]), 6.76);
  EXPECT_GT(num(slope["ci_high"]), 6.76);
  EXPECT_LT(num(intercept["ci_low"]), -7.0);
  EXPECT_GT(num(intercept["ci_high"]), -7.0);
}

// The hybrid model (Eq. 3.49) beside the fitted direction law: A = S_p /
// |C1 C2| (deg) at the fitted P_l, phase 0.
TEST(FitCommand, ModelFilePutsTheHybridPredictionBesideTheDirectionLaw) {
  const fs::path table = synth_table("fit-model", "hybrid-direction --seed 4");
  const fs::path dir = test::fresh_dir("fit-model-out");
  test::write_text(dir / "m.yaml",
                   "contacts: {push_mm: [10, -40], fixed_mm: [0, 40], "
                   "spring_mm: [30, -40]}\n"
                   "stiffness: {spring_n_per_mm: 1, fixed_y_n_per_mm: 2}\n"
                   "push: {alpha_deg: 30, distance_mm: 3}\n");
  const fs::path out = dir / "out";
  const auto r = fit(table, out, "--model " + q(dir / "m.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(test::read_text(out / "fits.json"));
  const nlohmann::json* direction = nullptr;
  for (const auto& f : j["fits"]) {
    if (f["law"] == "direction")
      direction = &f;
    else
      EXPECT_FALSE(f.contains("model")) << f["law"];
  }
  ASSERT_NE(direction, nullptr);
  const auto& model = (*direction)["model"];
  const double l12 = std::sqrt(10.0 * 10 + 80.0 * 80);
  // P_l of the fitted group (8 mm), not the model file's push distance.
  EXPECT_EQ(model["distance_mm"].get<double>(), 8.0);
  EXPECT_NEAR(model["contact_distance_mm"].get<double>(), l12, 1e-9);
  EXPECT_NEAR(model["amplitude_deg"].get<double>(), 8 / l12 * 180 / M_PI, 1e-9);
  EXPECT_EQ(model["phase_deg"].get<double>(), 0.0);
  EXPECT_EQ(model["equation"], "3.49");
  EXPECT_NEAR(model["amplitude_minus_fitted_deg"].get<double>(),
              8 / l12 * 180 / M_PI -
                  (*direction)["params"]["amplitude"]["value"].get<double>(),
              1e-9);
  EXPECT_TRUE(fs::exists(out / "direction_delta_deg.png"));
  EXPECT_NE(r.output.find("hybrid model (Eq. 3.49"), std::string::npos)
      << r.output;
  // A bad model file is exit 2 naming it, and nothing is written.
  test::write_text(dir / "bad.yaml", "contacts: {}\n");
  const auto bad =
      fit(table, dir / "bad-out", "--model " + q(dir / "bad.yaml"));
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("bad.yaml"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(dir / "bad-out" / "fits.csv"));
}

// Per sequence the push of the largest |delta| and trans_mm there; mean,
// se = sd / sqrt(n), t_{n-1} interval, computed here from the table.
struct Maxima {
  std::vector<double> rotation, error, per_deg;
};
Maxima maxima_of(const fs::path& table) {
  const CsvTable t = read_csv(table.string());
  std::map<std::string, std::pair<double, std::string>> best;  // seq -> max
  for (const auto& row : t.rows) {
    const std::string& d = row[t.column("delta_deg")];
    if (d.empty()) continue;
    auto& b = best[row[t.column("sequence")]];
    if (std::fabs(num(d)) > b.first)
      b = {std::fabs(num(d)), row[t.column("trans_mm")]};
  }
  Maxima m;
  for (const auto& [seq, b] : best) {
    m.rotation.push_back(b.first);
    if (b.second.empty()) continue;
    m.error.push_back(num(b.second));
    m.per_deg.push_back(num(b.second) / b.first);
  }
  return m;
}

void expect_mean(std::map<std::string, std::string>& row,
                 const std::vector<double>& v, const char* what) {
  double mean = 0, ss = 0;
  for (double x : v) mean += x / v.size();
  for (double x : v) ss += (x - mean) * (x - mean);
  EXPECT_NEAR(num(row["value"]), mean, 1e-7 * std::fabs(mean)) << what;
  EXPECT_EQ(row["n"], std::to_string(v.size())) << what;
  if (v.size() < 2) {
    EXPECT_EQ(row["se"], "") << what;
    EXPECT_EQ(row["ci_low"], "") << what;
    return;
  }
  const double se = std::sqrt(ss / (v.size() - 1) / v.size());
  EXPECT_NEAR(num(row["se"]), se, 1e-6 * se) << what;
  // t_{0.975} with 1 dof is tan(0.475 pi) = 12.7062...
  if (v.size() == 2) {
    EXPECT_NEAR(num(row["ci_high"]), mean + std::tan(0.475 * M_PI) * se,
                1e-6 * mean)
        << what;
  }
}

TEST(FitCommand, ComparisonRecoversTheGeneratorsMaxima) {
  const fs::path enhanced = synth_table("fit-cmp-e", "enhanced --seed 5");
  const fs::path virtual_frame =
      synth_table("fit-cmp-v", "virtual-frame --seed 5");
  const fs::path out = test::fresh_dir("fit-cmp-out");
  const auto r =
      fit(enhanced, out, "--law comparison --compare " + q(virtual_frame));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto m = fits(out);
  EXPECT_EQ(m.size(), 6u);
  // The generator's laws (lib/synth/motion_model.cc, sections 4.8-4.9):
  // enhanced 18 deg with 4.6 mm, virtual frame 12 deg with 3.7 mm, at the
  // last push of each sequence; 2 % and 5 % push-to-push variation.
  struct Truth {
    std::string session;
    fs::path table;
    double rotation, error;
  };
  for (const Truth& t :
       {Truth{"enhanced-yaw-s5", enhanced, 18.0, 4.6},
        Truth{"virtual-frame-yaw-s5", virtual_frame, 12.0, 3.7}}) {
    const std::string key = "comparison/" + t.session + "/";
    auto& rot = m[key + "max_rotation_deg"];
    auto& err = m[key + "position_error_mm"];
    auto& per = m[key + "mm_per_deg"];
    EXPECT_EQ(rot["x"], "delta_deg,trans_mm");
    EXPECT_NEAR(num(rot["value"]), t.rotation, 0.04 * t.rotation);
    EXPECT_NEAR(num(err["value"]), t.error, 0.1 * t.error);
    EXPECT_NEAR(num(per["value"]), t.error / t.rotation,
                0.1 * t.error / t.rotation);
    EXPECT_LT(num(rot["ci_low"]), t.rotation);
    EXPECT_GT(num(rot["ci_high"]), t.rotation);
    // Exactly the maxima of the table.
    const Maxima hand = maxima_of(t.table);
    ASSERT_EQ(hand.rotation.size(), 2u);
    expect_mean(rot, hand.rotation, "rotation");
    expect_mean(err, hand.error, "error");
    expect_mean(per, hand.per_deg, "per degree");
  }
  // Table 4.2's ordering: enhanced rotates further with less error per deg.
  EXPECT_GT(
      num(m["comparison/enhanced-yaw-s5/max_rotation_deg"]["value"]),
      num(m["comparison/virtual-frame-yaw-s5/max_rotation_deg"]["value"]));
  EXPECT_LT(num(m["comparison/enhanced-yaw-s5/mm_per_deg"]["value"]),
            num(m["comparison/virtual-frame-yaw-s5/mm_per_deg"]["value"]));
  EXPECT_TRUE(fs::exists(out / "comparison_trans_mm.png"));
  const auto j = nlohmann::json::parse(test::read_text(out / "fits.json"));
  EXPECT_EQ(j["fits"][0]["manipulations"].size(), 2u);
  // --law all with --compare: the other laws of the first table, and the
  // comparison of both.
  const fs::path all = test::fresh_dir("fit-cmp-all");
  ASSERT_EQ(fit(enhanced, all, "--compare " + q(virtual_frame)).exit_code, 0);
  auto ma = fits(all);
  EXPECT_TRUE(ma.count("distance/pk1/slope"));
  EXPECT_TRUE(ma.count("comparison/virtual-frame-yaw-s5/mm_per_deg"));
  // Without --compare, --law all leaves the comparison out.
  const fs::path plain = test::fresh_dir("fit-cmp-plain");
  ASSERT_EQ(fit(enhanced, plain).exit_code, 0);
  EXPECT_FALSE(fits(plain).count("comparison/enhanced-yaw-s5/mm_per_deg"));
}

TEST(FitCommand, ComparisonOfOneManipulationHasNoIntervalAndBadUseIsExit2) {
  const fs::path dir = test::fresh_dir("fit-cmp-hand");
  // Sequence 0: max |delta| 5 (trans 2); sequence 1: max |-6| with trans
  // missing, so its position error is left out, never 0.
  write(dir / "t.csv",
        "session,sequence,theta_deg,alpha_deg,distance_mm,delta_deg,trans_mm\n"
        "lab,0,-30,15,2,2,1\nlab,0,-30,15,4,5,2\nlab,0,-30,15,6,4,\n"
        "lab,1,-30,15,2,3,1.5\nlab,1,-30,15,4,-6,\nlab,1,-30,15,6,,9\n");
  const auto r = fit(dir / "t.csv", dir / "out", "--law comparison");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto m = fits(dir / "out");
  expect_mean(m["comparison/lab/max_rotation_deg"], {5, 6}, "rotation");
  expect_mean(m["comparison/lab/position_error_mm"], {2}, "error");
  expect_mean(m["comparison/lab/mm_per_deg"], {0.4}, "per degree");
  const auto j =
      nlohmann::json::parse(test::read_text(dir / "out" / "fits.json"));
  EXPECT_EQ(j["fits"][0]["left_out"], 1);
  EXPECT_TRUE(j["fits"][0]["manipulations"][1]["position_error_mm"].is_null());
  // --compare with a law other than comparison/all, a missing table, a
  // table without rotations: exit 2 naming the problem or file.
  auto bad = fit(dir / "t.csv", dir / "o2",
                 "--law distance --compare " + q(dir / "t.csv"));
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--compare"), std::string::npos) << bad.output;
  bad = fit(dir / "t.csv", dir / "o3",
            "--law comparison --compare " + q(dir / "none.csv"));
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("none.csv"), std::string::npos) << bad.output;
  write(dir / "flat.csv",
        "theta_deg,alpha_deg,distance_mm,delta_deg\n"
        "0,0,4,\n0,0,6,\n");
  bad = fit(dir / "t.csv", dir / "o4",
            "--law comparison --compare " + q(dir / "flat.csv"));
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("flat.csv"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("no push has a value for delta_deg"),
            std::string::npos)
      << bad.output;
  EXPECT_FALSE(fs::exists(dir / "o4" / "fits.csv"));
}

TEST(FitCommand, DegenerateTablesAreExit2Errors) {
  const fs::path dir = test::fresh_dir("fit-degenerate");
  const std::string header =
      "theta_deg,alpha_deg,distance_mm,pk1,pk2,pk4,delta_deg,trans_mm\n";
  // One distance, asked for the distance law by name.
  write(dir / "one_distance.csv",
        header +
            "0,0,8,20,1,0.5,4.5,1\n0,15,8,21,1,0.4,4.8,1.1\n"
            "0,30,8,19,1.2,0.3,4.4,1.2\n");
  auto r = fit(dir / "one_distance.csv", dir / "o1", "--law distance");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("one_distance.csv"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("every push has distance_mm = 8"), std::string::npos)
      << r.output;
  // All angles equal, asked for the direction law.
  write(dir / "one_angle.csv",
        header +
            "0,15,4,5,1,0.5,2,1\n0,15,6,12,1,0.4,3.3,1.1\n"
            "0,15,8,19,1.2,0.3,4.4,1.2\n");
  r = fit(dir / "one_angle.csv", dir / "o2", "--law direction");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("not identifiable"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "o2" / "fits.csv"));
  // Fewer points than parameters + 1: two distances, two pushes.
  write(dir / "two.csv",
        header + "0,0,4,5,1,0.5,2,1\n0,0,6,12,1,0.4,3.3,1.1\n");
  r = fit(dir / "two.csv", dir / "o3", "--law distance");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("at least 3 are needed"), std::string::npos)
      << r.output;
  // delta 0 at every angle: A = 0 leaves the phase free.
  write(dir / "flat.csv",
        "theta_deg,alpha_deg,distance_mm,delta_deg\n"
        "0,-30,8,0\n0,0,8,0\n0,30,8,0\n0,60,8,0\n");
  r = fit(dir / "flat.csv", dir / "o5", "--law direction");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("amplitude is 0"), std::string::npos) << r.output;
  // Noise only: A's interval includes 0, which the fit reports.
  write(dir / "noise.csv",
        "theta_deg,alpha_deg,distance_mm,delta_deg\n0,-30,8,0.1\n"
        "0,0,8,-0.05\n0,30,8,0.02\n0,60,8,-0.1\n0,-60,8,0.03\n");
  r = fit(dir / "noise.csv", dir / "o6", "--law direction");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("the phase (best alpha) is not identified"),
            std::string::npos)
      << r.output;
  // The stiffness law on a table without its columns.
  r = fit(dir / "one_angle.csv", dir / "o4", "--law stiffness");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("spring_disp_mm"), std::string::npos) << r.output;
}

TEST(FitCommand, MissingCellsAreLeftOutAndCountedNeverZero) {
  const fs::path dir = test::fresh_dir("fit-missing");
  write(dir / "t.csv",
        "theta_deg,alpha_deg,distance_mm,pk1,delta_deg,spring_disp_mm,"
        "spring_pdc\n"
        "0,0,4,4.4,2,0.5,-3.6\n0,0,5,,2.7,1,0\n0,0,6,12,3.3,1.5,3.1\n"
        "0,0,7,15.9,,2,6.6\n0,0,8,19.5,4.5,2.5,10\n0,0,9,23.3,5.1,,13.4\n");
  const auto r = fit(dir / "t.csv", dir / "out");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto m = fits(dir / "out");
  EXPECT_EQ(m["distance/pk1/slope"]["n"], "5");
  EXPECT_EQ(m["distance/delta_deg/slope"]["n"], "5");
  EXPECT_EQ(m["stiffness/spring_pdc/slope"]["n"], "5");
  EXPECT_EQ(m["stiffness/spring_pdc/slope"]["x"], "spring_disp_mm");
  // Closed form over the 5 complete pk1 rows (x = 4, 6, 7, 8, 9).
  const double xs[] = {4, 6, 7, 8, 9}, ys[] = {4.4, 12, 15.9, 19.5, 23.3};
  double mx = 0, my = 0;
  for (int i = 0; i < 5; ++i) mx += xs[i] / 5, my += ys[i] / 5;
  double sxy = 0, sxx = 0;
  for (int i = 0; i < 5; ++i)
    sxy += (xs[i] - mx) * (ys[i] - my), sxx += (xs[i] - mx) * (xs[i] - mx);
  EXPECT_NEAR(num(m["distance/pk1/slope"]["value"]), sxy / sxx,
              1e-6 * sxy / sxx);
  const auto j = nlohmann::json::parse(test::read_text(dir / "out/fits.json"));
  EXPECT_EQ(j["fits"][0]["left_out"], 1);
}

// fingers.csv rows (formats: docs/cli.md) for one push: th, ff, mf, rf with
// their pdc_peak ("" for an empty cell).
std::string finger_rows(const std::string& session, int push,
                        const std::string& th, const std::string& ff,
                        const std::string& rf) {
  std::string rows;
  const std::pair<const char*, std::string> fingers[] = {
      {"th", th}, {"ff", ff}, {"mf", "0.5"}, {"rf", rf}};
  for (const auto& [finger, peak] : fingers) {
    const std::string role = std::string(finger) == "ff"   ? "push"
                             : std::string(finger) == "rf" ? "spring"
                                                           : "other";
    rows += session + "," + std::to_string(push) + "," + finger + "," + role +
            ",0,1,2,0.5," + peak + ",3.1\n";
  }
  return rows;
}

// Runs fit and expects its exit code and a piece of its output.
void expect_fit(const fs::path& table, const fs::path& out,
                const std::string& args, int code, const std::string& text) {
  const auto r = fit(table, out, args);
  EXPECT_EQ(r.exit_code, code) << args << "\n" << r.output;
  EXPECT_NE(r.output.find(text), std::string::npos) << text << "\n" << r.output;
}

const char kFingersHeader[] =
    "session,push_id,finger,role,pdc_0,pdc_1,pdc_2,pdc_3,pdc_peak,t_peak\n";

// Thumb = 1.0 (index + ring) + 5 plus known residuals, by closed form: the
// pushes are matched by (session, push_id), a push with an empty rf or
// without fingers rows is left out and counted, never taken as 0.
TEST(FitCommand, ForceBalanceMatchesTheClosedFormOverMatchedPushes) {
  const fs::path dir = test::fresh_dir("fit-force-balance");
  const std::vector<double> ff{10, 15, 22, 30, 41, 50}, rf{3, 5, 4, 8, 9, 12};
  const std::vector<double> residual{0.4, -0.3, 0.1, -0.5, 0.2, 0.1};
  std::string pushes = "session,push_id,theta_deg,alpha_deg,distance_mm\n";
  std::string fingers = kFingersHeader;
  std::vector<double> x, y;
  for (int i = 0; i < 6; ++i) {
    pushes += "lab," + std::to_string(i) + ",-30,15,8\n";
    x.push_back(ff[i] + rf[i]);
    y.push_back(1.0 * x.back() + 5 + residual[i]);
    fingers +=
        finger_rows("lab", i, exact(y.back()), exact(ff[i]), exact(rf[i]));
    // The same push_id in another session: must not be matched.
    fingers += finger_rows("other", i, "900", "1", "1");
  }
  pushes += "lab,6,-30,15,8\nlab,7,-30,15,8\n";
  fingers += finger_rows("lab", 6, "40", "30", "");  // rf missing
  write(dir / "pushes.csv", pushes);
  write(dir / "fingers.csv", fingers);
  // By name, and with the fingers.csv beside the table by default.
  const auto r = fit(dir / "pushes.csv", dir / "out", "--law force_balance");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto m = fits(dir / "out");
  EXPECT_EQ(m.size(), 2u);
  const Ols o = ols(x, y);
  const double t4 = 2.7764451051977987;  // t_{0.975} with 4 dof
  auto& slope = m["force_balance/th_pdc_peak/slope"];
  expect_param(slope, o.slope, o.se_slope, t4, "slope");
  expect_param(m["force_balance/th_pdc_peak/intercept"], o.intercept,
               o.se_intercept, t4, "intercept");
  EXPECT_NEAR(num(slope["value"]), 1.0, 0.02);
  EXPECT_EQ(slope["x"], "ff_pdc_peak+rf_pdc_peak");
  EXPECT_EQ(slope["n"], "6");
  const auto j =
      nlohmann::json::parse(test::read_text(dir / "out" / "fits.json"));
  EXPECT_EQ(j["fits"][0]["left_out"], 2);
  EXPECT_TRUE(fs::exists(dir / "out" / "force_balance_th_pdc_peak.png"));
  const auto p =
      nlohmann::json::parse(test::read_text(dir / "out" / "provenance.json"));
  EXPECT_NE(p.dump().find("fingers.csv"), std::string::npos) << p.dump();
  // --fingers names another file; --law all fits it beside the others.
  fs::rename(dir / "fingers.csv", dir / "f.csv");
  const auto all =
      fit(dir / "pushes.csv", dir / "all", "--fingers " + q(dir / "f.csv"));
  ASSERT_EQ(all.exit_code, 0) << all.output;
  EXPECT_EQ(test::read_text(dir / "all" / "fits.csv"),
            test::read_text(dir / "out" / "fits.csv"));
}

TEST(FitCommand, ForceBalanceWithoutFingersOrThumbIsSkippedOrExit2) {
  const fs::path dir = test::fresh_dir("fit-force-balance-bad");
  // pk1 for a distance law to fit beside a skipped force balance.
  std::string pushes = "session,push_id,theta_deg,alpha_deg,distance_mm,pk1\n";
  for (int i = 0; i < 4; ++i)
    pushes += "lab," + std::to_string(i) + ",-30,15," + std::to_string(4 + i) +
              "," + std::to_string(4 * i + 1 + i % 2) + "\n";
  write(dir / "none" / "pushes.csv", pushes);
  const fs::path table = dir / "none" / "pushes.csv";
  // No fingers.csv beside the table: by name exit 2 naming the table and
  // the file looked for, nothing written; under --law all skipped.
  expect_fit(table, dir / "o1", "--law force_balance", 2,
             table.string() +
                 ": law force_balance: no fingers.csv beside the table (" +
                 (dir / "none" / "fingers.csv").string() + " does not exist");
  EXPECT_FALSE(fs::exists(dir / "o1" / "fits.csv"));
  expect_fit(table, dir / "o1", "", 0,
             "skipped force_balance: no fingers.csv beside");
  // Fingers without th rows (a log without th_pdc).
  std::string fingers = kFingersHeader;
  for (int i = 0; i < 4; ++i) {
    fingers += "lab," + std::to_string(i) + ",ff,push,0,1,2,0,9,3\n";
    fingers += "lab," + std::to_string(i) + ",rf,spring,0,1,2,0,4,3\n";
  }
  write(dir / "no_th.csv", fingers);
  const std::string no_th = "--fingers " + q(dir / "no_th.csv");
  expect_fit(
      table, dir / "o2", "--law force_balance " + no_th, 2,
      "law force_balance: no th rows in " + (dir / "no_th.csv").string());
  expect_fit(table, dir / "o3", no_th, 0,
             "skipped force_balance: no th rows in");
  const auto j =
      nlohmann::json::parse(test::read_text(dir / "o3" / "fits.json"));
  EXPECT_NE(j["skipped"].dump().find("force_balance: no th rows"),
            std::string::npos);
  // --fingers with another law; a bad finger; a finger twice: exit 2.
  expect_fit(table, dir / "o4", "--law distance " + no_th, 2,
             "--fingers goes with --law force_balance");
  const char* first = "lab,0,th,other,0,1,2,0,9,3\n";
  write(
      dir / "bad.csv",
      kFingersHeader + (first + std::string("lab,0,index,push,0,1,2,0,9,3\n")));
  expect_fit(table, dir / "o5", "--fingers " + q(dir / "bad.csv"), 2,
             "bad.csv:3: column 'finger': expected one of th ff mf rf lf, "
             "got 'index'");
  write(dir / "twice.csv", kFingersHeader + (first + std::string(first)));
  expect_fit(table, dir / "o6", "--fingers " + q(dir / "twice.csv"), 2,
             "twice.csv:3: finger th of session 'lab' push 0 is already on "
             "line 2");
}

// rot_err_deg = sqrt(max(0, rot_deg^2 - delta_deg^2)) by hand (3-4-5
// triangles), fitted against P_l by closed form; visual_ok = 0 and empty
// cells leave a push out.
TEST(FitCommand, RotationalErrorIsTheRotationOffTheExpectedAxis) {
  const fs::path dir = test::fresh_dir("fit-rot-err");
  write(dir / "t.csv",
        "theta_deg,alpha_deg,distance_mm,rot_deg,delta_deg,visual_ok\n"
        "0,0,4,2.5,1.5,1\n"      // 2
        "0,0,5,5,3,1\n"          // 4
        "0,0,6,5,-3,1\n"         // 4: the sign of delta does not matter
        "0,0,7,13,12,1\n"        // 5
        "0,0,8,3,3.0000001,1\n"  // 0: rounding, not NaN
        "0,0,9,10,6,1\n"         // 8
        "0,0,10,10,6,0\n"        // visual_ok = 0: left out
        "0,0,11,,6,1\n");        // no rot_deg: left out
  const auto r = fit(dir / "t.csv", dir / "out", "--law distance");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto m = fits(dir / "out");
  const Ols o = ols({4, 5, 6, 7, 8, 9}, {2, 4, 4, 5, 0, 8});
  const double t4 = 2.7764451051977987;
  auto& slope = m["distance/rot_err_deg/slope"];
  expect_param(slope, o.slope, o.se_slope, t4, "slope");
  expect_param(m["distance/rot_err_deg/intercept"], o.intercept, o.se_intercept,
               t4, "intercept");
  EXPECT_EQ(slope["x"], "distance_mm");
  EXPECT_EQ(slope["n"], "6");
  EXPECT_TRUE(fs::exists(dir / "out" / "distance_rot_err_deg.png"));
  EXPECT_TRUE(fs::exists(dir / "out" / "distance_attitude.png"));
  // Without a rot_deg column the law is skipped, saying why.
  write(dir / "no_rot.csv",
        "theta_deg,alpha_deg,distance_mm,delta_deg\n0,0,4,2\n0,0,5,3\n"
        "0,0,6,3.5\n");
  const auto n = fit(dir / "no_rot.csv", dir / "o2", "--law distance");
  ASSERT_EQ(n.exit_code, 0) << n.output;
  EXPECT_NE(n.output.find("skipped distance rot_err_deg: the table has no "
                          "rot_deg column"),
            std::string::npos)
      << n.output;
  EXPECT_FALSE(fs::exists(dir / "o2" / "distance_attitude.png"));
}

// "b = −10.6 [−11.8, −9.39] counts/s": the printed intercept, its interval
// and fits.csv's agree in sign and value; fits.json has the same equation.
TEST(FitCommand, NegativeInterceptPrintsItsSignedInterval) {
  const fs::path dir = test::fresh_dir("fit-signed");
  std::string table = "theta_deg,alpha_deg,distance_mm,pk1\n";
  const double noise[] = {0.3, -0.2, 0.1, -0.4, 0.25, 0.05, -0.1};
  for (int i = 0; i < 7; ++i) {
    table += "0,0," + std::to_string(4 + i) + "," +
             exact(3.79 * (4 + i) - 10.75 + noise[i]) + "\n";
  }
  write(dir / "t.csv", table);
  const auto r = fit(dir / "t.csv", dir / "out", "--law distance");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::string line;
  std::istringstream lines(r.output);
  while (std::getline(lines, line) && line.rfind("distance pk1:", 0) != 0) {
  }
  ASSERT_EQ(line.rfind("distance pk1: pk1 = a·P_l + b; a = ", 0), 0u)
      << r.output;
  // U+2212 minus signs read as '-'.
  std::string ascii = line;
  for (size_t at; (at = ascii.find("−")) != std::string::npos;)
    ascii.replace(at, std::string("−").size(), "-");
  const std::string number = "(-?[0-9.]+(?:e[-+]?[0-9]+)?)";
  std::smatch b;
  ASSERT_TRUE(std::regex_search(ascii, b,
                                std::regex("b = " + number + " \\[" + number +
                                           ", " + number + "\\] counts/s \\(")))
      << line;
  auto m = fits(dir / "out");
  auto& row = m["distance/pk1/intercept"];
  ASSERT_LT(num(row["ci_high"]), 0) << "the test wants a negative interval";
  for (int k = 1; k <= 3; ++k) {
    const char* column[] = {"", "value", "ci_low", "ci_high"};
    const double csv = num(row[column[k]]), printed = std::stod(b[k]);
    EXPECT_LT(printed, 0) << column[k];
    // Three significant digits.
    EXPECT_NEAR(printed, csv, 0.005 * std::fabs(csv)) << column[k];
  }
  EXPECT_LT(std::stod(b[2]), std::stod(b[1]));
  EXPECT_LT(std::stod(b[1]), std::stod(b[3]));
  const auto j =
      nlohmann::json::parse(test::read_text(dir / "out" / "fits.json"));
  const std::string equation = j["fits"][0]["equation"];
  EXPECT_NE(line.find(equation), std::string::npos) << equation;
  EXPECT_EQ(j["fits"][0]["params"]["intercept"]["symbol"], "b");
  EXPECT_EQ(j["fits"][0]["params"]["intercept"]["unit"], "counts/s");
}

}  // namespace
}  // namespace pushlab
