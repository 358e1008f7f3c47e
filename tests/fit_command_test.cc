// pushlab fit (issue 5, cli.md): the laws recovered from generated tables,
// the output files and their names, degenerate tables as exit-2 errors,
// missing cells left out and counted, deterministic bytes.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "io/csv_reader.h"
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
    // fits.csv holds 9 significant digits, fits.json all.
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
// session (features_test's, shared: only extract is extra) recovers the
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

}  // namespace
}  // namespace pushlab
