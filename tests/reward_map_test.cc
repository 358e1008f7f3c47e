// pushlab reward-map (docs/cli.md, issue 4): rewards of a hand-made table
// against values worked out by hand, missing features left out and counted,
// exit 2 for bad input, deterministic bytes, one map per distance, and on
// generated sessions (table-only and one extracted) the best combined cell
// against the session's true best, with the pK' sensitivity of Figs. 4.18
// and 4.23.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <random>

#include "pushlab/io/csv_reader.h"
#include "pushlab/synth/motion_model.h"
#include "pushlab/synth/session_generator.h"
#include "pushlab/synth/timeline.h"
#include "reward_tables.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

using test::q;

test::RunResult reward_map(const fs::path& table, const fs::path& out,
                           const std::string& options) {
  return test::run(test::pushlab() + " reward-map " + q(table) + " -o " +
                   q(out) + " " + options);
}

nlohmann::json read_json(const fs::path& p) {
  return nlohmann::json::parse(test::read_text(p));
}

using Cell = std::pair<double, double>;

Cell best_cell(const fs::path& out, const std::string& reward) {
  const auto j = read_json(out / "best.json")[reward]["grid"];
  return {j["theta_deg"].get<double>(), j["alpha_deg"].get<double>()};
}

// Five pushes in four cells of a 2 x 2 grid with pK' = 0, w = 1,
// V_r' = z, w_H = 1, w_V = 10, so that every reward is simple by hand:
//   A (0, 0):   pK = (3, 4, 0)  V_z = 0.1  R_H = -5   R_V = 0.1  R_total = -4
//   B (0, 0):   pK = (6, 8, 0)  V_z = 0.3  R_H = -10  R_V = 0.3  R_total = -7
//   C (0, 15):  pK = (1, 2, 2)  V_z = 0.2  R_H = -3   R_V = 0.2  R_total = -1
//   D (15, 0):  pK = (0, 0, 0)  no V_r (visual_ok 0)  R_H = 0
//   E (15, 15): no pK (empty)   V_z = 0.5            R_V = 0.5
const char* kHandTable =
    "session,push_id,theta_deg,alpha_deg,distance_mm,pk1,pk2,pk3,pk4,vr_x,"
    "vr_y,vr_z,delta_deg,haptic_ok,visual_ok\n"
    "hand,0,0,0,4,3,4,0,0,0,0,0.1,5.7,1,1\n"
    "hand,1,0,0,4,6,8,0,0,0,0,0.3,17.2,1,1\n"
    "hand,2,0,15,4,1,2,0,2,0,0,0.2,11.5,1,1\n"
    "hand,3,15,0,4,0,0,0,0,0.1,0.2,0.3,,1,0\n"
    "hand,4,15,15,4,,,,,0,0,0.5,28.6,0,1\n";
const char* kHandOptions =
    "--pk-ref 0,0,0 --pk-weights 1,1,1 --axis 0,0,1 --wh 1 --wv 10";

fs::path hand_table(const std::string& name) {
  const fs::path dir = test::fresh_dir(name);
  test::write_text(dir / "pushes.csv", kHandTable);
  return dir / "pushes.csv";
}

TEST(RewardMap, HandTableGivesTheHandComputedGrid) {
  const fs::path table = hand_table("rm-hand");
  const fs::path out = table.parent_path() / "out";
  const auto r = reward_map(table, out, kHandOptions);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const CsvTable g = read_csv((out / "reward_grid.csv").string());
  ASSERT_EQ(g.header,
            (std::vector<std::string>{"theta_deg", "alpha_deg", "n", "r_h",
                                      "r_h_sd", "r_v", "r_v_sd", "r_total",
                                      "r_total_sd", "n_h", "n_v", "n_total"}));
  ASSERT_EQ(g.rows.size(), 4u);  // cells only where pushes exist
  auto cell = [&](size_t row, const char* column) {
    return g.optional_number(row, g.require_column(column));
  };
  // (0, 0): A and B. R_H mean -7.5, sd sqrt(2 * 2.5^2 / 1) = 2.5 sqrt 2.
  EXPECT_EQ(*cell(0, "theta_deg"), 0);
  EXPECT_EQ(*cell(0, "alpha_deg"), 0);
  EXPECT_EQ(*cell(0, "n"), 2);
  EXPECT_NEAR(*cell(0, "r_h"), -7.5, 1e-9);
  EXPECT_NEAR(*cell(0, "r_h_sd"), 2.5 * std::sqrt(2.0), 1e-8);
  EXPECT_NEAR(*cell(0, "r_v"), 0.2, 1e-9);
  EXPECT_NEAR(*cell(0, "r_v_sd"), 0.1 * std::sqrt(2.0), 1e-8);
  EXPECT_NEAR(*cell(0, "r_total"), -5.5, 1e-9);
  EXPECT_NEAR(*cell(0, "r_total_sd"), 1.5 * std::sqrt(2.0), 1e-8);
  // (0, 15): C alone, no sd.
  EXPECT_EQ(*cell(1, "alpha_deg"), 15);
  EXPECT_NEAR(*cell(1, "r_h"), -3, 1e-9);
  EXPECT_FALSE(cell(1, "r_h_sd"));
  EXPECT_NEAR(*cell(1, "r_total"), -1, 1e-9);
  // (15, 0): D has no V_r: R_V and R_total stay empty, never 0.
  EXPECT_EQ(*cell(2, "theta_deg"), 15);
  EXPECT_EQ(*cell(2, "r_h"), 0);
  EXPECT_FALSE(cell(2, "r_v"));
  EXPECT_FALSE(cell(2, "r_total"));
  EXPECT_EQ(*cell(2, "n"), 1);
  EXPECT_EQ(*cell(2, "n_v"), 0);
  // (15, 15): E has no pk.
  EXPECT_FALSE(cell(3, "r_h"));
  EXPECT_NEAR(*cell(3, "r_v"), 0.5, 1e-9);
  EXPECT_EQ(*cell(3, "n_h"), 0);

  const auto best = read_json(out / "best.json");
  // Haptic: 0 at (15, 0) beats -7.5 and -3; the only local maximum.
  EXPECT_EQ(best["haptic"]["grid"]["theta_deg"], 15.0);
  EXPECT_EQ(best["haptic"]["grid"]["alpha_deg"], 0.0);
  EXPECT_EQ(best["haptic"]["grid"]["value"], 0.0);
  ASSERT_EQ(best["haptic"]["local_maxima"].size(), 1u);
  // Visual: 0.5 at (15, 15); (0, 0) and (0, 15) tie at 0.2: no maxima.
  EXPECT_EQ(best["visual"]["grid"]["theta_deg"], 15.0);
  EXPECT_EQ(best["visual"]["grid"]["alpha_deg"], 15.0);
  EXPECT_NEAR(best["visual"]["grid"]["value"].get<double>(), 0.5, 1e-12);
  EXPECT_EQ(best["visual"]["local_maxima"].size(), 1u);
  // Combined: -1 at (0, 15) over -5.5.
  EXPECT_EQ(best["combined"]["grid"]["theta_deg"], 0.0);
  EXPECT_EQ(best["combined"]["grid"]["alpha_deg"], 15.0);
  EXPECT_NEAR(best["combined"]["grid"]["value"].get<double>(), -1, 1e-12);
  // A 2 x 2 grid has no 3-point neighbourhood: the sub-grid is the cell,
  // without an interval; every cell lies on the border.
  EXPECT_EQ(best["combined"]["subgrid"]["model"], "none");
  EXPECT_EQ(best["combined"]["subgrid"]["alpha_deg"], 15.0);
  EXPECT_TRUE(best["combined"]["subgrid"]["theta_ci"].is_null());
  EXPECT_TRUE(best["combined"]["subgrid"]["alpha_sd"].is_null());
  EXPECT_NE(best["combined"]["subgrid"]["ci_reason"].get<std::string>().find(
                "no sub-grid fit"),
            std::string::npos);
  EXPECT_EQ(best["combined"]["grid"]["on_border"], true);
  EXPECT_EQ(best["haptic"]["local_maxima"][0]["on_border"], true);
  // Cells without a reward are listed (and drawn as missing): (15, 0) has
  // no V_r, (15, 15) no pK; R_total lacks both.
  EXPECT_EQ(best["haptic"]["cells_without_value"],
            nlohmann::json::parse(
                R"([{"theta_deg": 15.0, "alpha_deg": 15.0, "n": 1}])"));
  EXPECT_EQ(best["visual"]["cells_without_value"],
            nlohmann::json::parse(
                R"([{"theta_deg": 15.0, "alpha_deg": 0.0, "n": 1}])"));
  EXPECT_EQ(best["combined"]["cells_without_value"].size(), 2u);
  EXPECT_EQ(best["combined"]["cells_without_value"][1]["alpha_deg"], 15.0);
  // Left out and counted: E (haptic), D (visual), both (combined).
  EXPECT_EQ(best["pushes"]["total"], 5);
  EXPECT_EQ(best["pushes"]["haptic"]["used"], 4);
  EXPECT_EQ(best["pushes"]["haptic"]["left_out"], 1);
  EXPECT_EQ(best["pushes"]["visual"]["left_out"], 1);
  EXPECT_EQ(best["pushes"]["combined"]["left_out"], 2);
  EXPECT_NE(r.output.find("4 of 5 pushes used, 1 left out"), std::string::npos)
      << r.output;

  for (const char* f :
       {"haptic_reward.png", "visual_reward.png", "combined_reward.png",
        "rotation_axes.png", "covariance.png"}) {
    const std::string png = test::read_text(out / f);
    EXPECT_GT(png.size(), 10000u) << f;
    EXPECT_EQ(png.substr(1, 3), "PNG") << f;
  }
  // The covariance diagram's tables: the columns that vary (P_l is
  // constant), pk1 + pk2 among them, square, with a leading name column
  // and the trailing by_construction column.
  const CsvTable c = read_csv((out / "correlation.csv").string());
  EXPECT_EQ(c.header.front(), "variable");
  EXPECT_EQ(c.header.back(), "by_construction");
  EXPECT_EQ(c.column("distance_mm"), -1);
  EXPECT_GE(c.column("pk1_plus_pk2"), 0);
  EXPECT_EQ(c.rows.size() + 2, c.header.size());
  const auto prov = read_json(out / "provenance.json");
  EXPECT_EQ(prov["command"], "reward-map");
  EXPECT_EQ(prov["inputs"][0]["path"], table.string());
}

TEST(RewardMap, ColumnsAreFoundByNameAndOutputsAreDeterministic) {
  const fs::path table = hand_table("rm-determinism");
  // The same table with its columns in another order and extra columns.
  CsvTable t = read_csv(table.string());
  std::string shuffled = "note";
  for (size_t c = t.header.size(); c-- > 0;) shuffled += "," + t.header[c];
  shuffled += "\n";
  for (const auto& row : t.rows) {
    shuffled += "x";
    for (size_t c = row.size(); c-- > 0;) shuffled += "," + row[c];
    shuffled += "\n";
  }
  const fs::path other = table.parent_path() / "shuffled.csv";
  test::write_text(other, shuffled);
  const fs::path a = table.parent_path() / "a", b = table.parent_path() / "b",
                 c = table.parent_path() / "c";
  const std::string options = std::string(kHandOptions) + " -q";
  ASSERT_EQ(reward_map(table, a, options + " --sensitivity").exit_code, 0);
  ASSERT_EQ(reward_map(table, b, options + " --sensitivity").exit_code, 0);
  ASSERT_EQ(reward_map(other, c, options).exit_code, 0);
  for (const char* f :
       {"reward_grid.csv", "best.json", "correlation.csv", "covariance.csv",
        "sensitivity.csv", "sensitivity/pk1_plus25_reward_grid.csv"}) {
    const std::string text = test::read_text(a / f);
    EXPECT_FALSE(text.empty()) << f;
    EXPECT_EQ(text, test::read_text(b / f)) << f;
    if (!fs::exists(c / f)) continue;  // c: without --sensitivity
    EXPECT_EQ(text, test::read_text(c / f)) << f;
  }
  EXPECT_TRUE(fs::exists(a / "sensitivity.png"));
  EXPECT_TRUE(fs::exists(a / "sensitivity" / "pk2_minus25_haptic_reward.png"));
}

TEST(RewardMap, BadInputExitsTwoNamingFileLineAndColumn) {
  const fs::path dir = test::fresh_dir("rm-errors");
  const std::string good = kHandTable;
  auto expect_error = [&](const std::string& name, const std::string& text,
                          const std::string& options,
                          const std::vector<std::string>& said) {
    const fs::path table = dir / (name + ".csv");
    test::write_text(table, text);
    const fs::path out = dir / (name + "-out");
    const auto r = reward_map(table, out, options);
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.output;
    for (const std::string& s : said) {
      EXPECT_NE(r.output.find(s), std::string::npos)
          << name << ": expected '" << s << "' in: " << r.output;
    }
    // Nothing half-written.
    EXPECT_FALSE(fs::exists(out / "reward_grid.csv")) << name;
  };
  std::string bad_cell = good;
  bad_cell.replace(bad_cell.find("6,8,0,0"), 7, "6,abc,0,0");
  expect_error("bad-cell", bad_cell, kHandOptions,
               {"bad-cell.csv:3:", "column 'pk2'", "'abc'"});
  std::string no_theta = good;
  no_theta.replace(no_theta.find("theta_deg"), 9, "theta");
  expect_error("no-theta", no_theta, kHandOptions,
               {"no-theta.csv:1:", "missing required column 'theta_deg'"});
  expect_error("no-haptic",
               "theta_deg,alpha_deg,distance_mm,pk1,pk2,pk4,vr_x,vr_y,vr_z\n"
               "0,0,4,,,,0,0,0.1\n15,0,4,1,2,,0,0,0.2\n",
               kHandOptions, {"no-haptic.csv", "R_H", "2 pushes", "pk4"});
  expect_error("no-visual",
               "theta_deg,alpha_deg,distance_mm,pk1,pk2,pk4\n0,0,4,1,2,3\n",
               kHandOptions,
               {"no-visual.csv", "R_V needs vr_x, vr_y, vr_z",
                "the table has no columns vr_x, vr_y, vr_z"});
  expect_error("header-only", "theta_deg,alpha_deg,distance_mm\n", kHandOptions,
               {"header-only.csv", "no pushes"});
  expect_error("no-settings", good, "--pk-ref 1,2,3",
               {"--manipulation", "--pk-weights", "--axis", "--wh", "--wv"});
  expect_error("bad-vector", good, "--manipulation yaw --pk-ref 1,2",
               {"--pk-ref", "three numbers"});
  expect_error("bad-distance", good, "--manipulation yaw --distance 6",
               {"--distance 6", "P_l = 4 mm"});
  expect_error("bad-flag",
               "theta_deg,alpha_deg,distance_mm,haptic_ok\n0,0,4,2\n",
               kHandOptions, {"bad-flag.csv:2:", "haptic_ok", "0 or 1"});
  const auto missing =
      reward_map(dir / "none.csv", dir / "none-out", "--manipulation yaw");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("none.csv"), std::string::npos);
}

// A 4 x 4 grid (theta, alpha = 0..45 by 15) of V_z (= R_V, and R_total
// with pK = pK' = 0) with a local maximum inside at (15, 15) = 0.5 and the
// largest value on the border at (45, 45) = 0.8; no other cell exceeds all
// its neighbours ((30, 45) = 0.4 ties with (45, 30)).
TEST(RewardMap, BestJsonMarksMaximaOnTheBorder) {
  const double vz[4][4] = {{0.1, 0.2, 0.1, 0.0},
                           {0.2, 0.5, 0.2, 0.1},
                           {0.1, 0.2, 0.3, 0.4},
                           {0.0, 0.1, 0.4, 0.8}};
  std::string text =
      "theta_deg,alpha_deg,distance_mm,pk1,pk2,pk4,vr_x,vr_y,vr_z\n";
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j)
      text += fmt::format("{},{},4,0,0,0,0,0,{}\n", 15 * i, 15 * j, vz[i][j]);
  }
  const fs::path dir = test::fresh_dir("rm-border");
  test::write_text(dir / "pushes.csv", text);
  const auto r = reward_map(dir / "pushes.csv", dir / "out",
                            std::string(kHandOptions) + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto best = read_json(dir / "out" / "best.json");
  for (const char* reward : {"visual", "combined"}) {
    const auto& m = best[reward]["local_maxima"];
    ASSERT_EQ(m.size(), 2u) << reward;
    EXPECT_EQ(m[0]["theta_deg"], 15.0);
    EXPECT_EQ(m[0]["alpha_deg"], 15.0);
    EXPECT_EQ(m[0]["on_border"], false);
    EXPECT_EQ(m[1]["theta_deg"], 45.0);
    EXPECT_EQ(m[1]["alpha_deg"], 45.0);
    EXPECT_EQ(m[1]["on_border"], true);
    EXPECT_EQ(best[reward]["grid"]["theta_deg"], 45.0);
    EXPECT_EQ(best[reward]["grid"]["on_border"], true);
  }
}

// The pairs of docs/methods.md section 2 and nothing else: pk1 + pk2 with
// pk1 and pk2, and delta with the components of V_r along V_r'.
TEST(RewardMap, CorrelationCsvFlagsExactlyThePairsThatHoldByConstruction) {
  // Every feature varies over these four pushes (P_l does not).
  const fs::path dir = test::fresh_dir("rm-by-construction");
  test::write_text(dir / "pushes.csv",
                   "theta_deg,alpha_deg,distance_mm,pk1,pk2,pk4,vr_x,vr_y,"
                   "vr_z,delta_deg\n"
                   "0,0,4,1,2,0,0.01,-0.02,0.03,1.1\n"
                   "0,15,4,3,1,1,0.02,-0.05,0.01,2.9\n"
                   "15,0,4,2,5,0,-0.01,-0.01,0.04,0.6\n"
                   "15,15,4,6,2,2,0.03,-0.03,0.02,1.7\n");
  int run = 0;
  auto flags = [&](const std::string& axis) {
    const fs::path out = dir / ("out" + std::to_string(run++));
    const auto r = reward_map(
        dir / "pushes.csv", out,
        "--pk-ref 0,0,0 --pk-weights 1,1,1 --wh 1 --wv 10 -q --axis " + axis);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const CsvTable c = read_csv((out / "correlation.csv").string());
    std::map<std::string, std::string> by;
    const int col = c.require_column("by_construction");
    for (size_t i = 0; i < c.rows.size(); ++i)
      by[c.rows[i][0]] = c.rows[i][col];
    return by;
  };
  std::map<std::string, std::string> z{{"theta_deg", ""},
                                       {"alpha_deg", ""},
                                       {"pk1", "pk1_plus_pk2"},
                                       {"pk2", "pk1_plus_pk2"},
                                       {"pk4", ""},
                                       {"pk1_plus_pk2", "pk1;pk2"},
                                       {"vr_x", ""},
                                       {"vr_y", ""},
                                       {"vr_z", "delta_deg"},
                                       {"delta_deg", "vr_z"}};
  EXPECT_EQ(flags("0,0,1"), z);  // yaw-like: delta = V_z (rad -> deg)
  auto y = z;
  y["vr_z"] = "";
  y["vr_y"] = "delta_deg";
  y["delta_deg"] = "vr_y";
  EXPECT_EQ(flags("0,-1,0"), y);  // pitch: delta = -V_y
  auto yz = y;
  yz["vr_z"] = "delta_deg";
  yz["delta_deg"] = "vr_y;vr_z";
  EXPECT_EQ(flags("0,0.6,0.8"), yz);  // both components count
}

// The sub-grid interval in best.json: from the pushes of a paraboloid
// table (reward_tables.h), holding its vertex, the same bytes with the
// fixed default seed, other intervals with another seed.
TEST(RewardMap, SubgridIntervalIsSeededAndHoldsTheTrueOptimum) {
  std::string text =
      "theta_deg,alpha_deg,distance_mm,pk1,pk2,pk4,vr_x,vr_y,vr_z\n";
  for (const auto& p : test::paraboloid_pushes(4, 1))
    text += fmt::format("{},{},4,0,0,0,0,0,{:.17g}\n", p.theta_deg, p.alpha_deg,
                        p.vz);
  const fs::path dir = test::fresh_dir("rm-bootstrap");
  test::write_text(dir / "pushes.csv", text);
  const std::string options = std::string(kHandOptions) + " -q";
  ASSERT_EQ(reward_map(dir / "pushes.csv", dir / "a", options).exit_code, 0);
  ASSERT_EQ(reward_map(dir / "pushes.csv", dir / "b", options).exit_code, 0);
  ASSERT_EQ(reward_map(dir / "pushes.csv", dir / "c", options + " --seed 2")
                .exit_code,
            0);
  const std::string a = test::read_text(dir / "a" / "best.json");
  EXPECT_EQ(a, test::read_text(dir / "b" / "best.json"));
  const auto best = nlohmann::json::parse(a);
  const auto& sub = best["visual"]["subgrid"];
  EXPECT_EQ(sub["model"], "full");
  EXPECT_EQ(sub["bootstrap"]["seed"], 1);
  EXPECT_EQ(sub["bootstrap"]["resamples"], 1000);
  EXPECT_FALSE(sub.contains("ci_reason"));
  const double t0 = sub["theta_ci"][0], t1 = sub["theta_ci"][1];
  const double a0 = sub["alpha_ci"][0], a1 = sub["alpha_ci"][1];
  EXPECT_LT(t0, test::kParaboloidTheta);
  EXPECT_GT(t1, test::kParaboloidTheta);
  EXPECT_LT(a0, test::kParaboloidAlpha);
  EXPECT_GT(a1, test::kParaboloidAlpha);
  EXPECT_LT(t1 - t0, 10);  // within the cell's neighbourhood, not all of it
  EXPECT_GT(sub["theta_sd"].get<double>(), 0);
  const auto other = read_json(dir / "c" / "best.json")["visual"]["subgrid"];
  EXPECT_EQ(other["bootstrap"]["seed"], 2);
  EXPECT_NE(other["theta_ci"], sub["theta_ci"]);
  EXPECT_EQ(read_json(dir / "a" / "provenance.json")["options"]["seed"], 1);
  // --bootstrap 0: none, and said so; 1 resample is no interval at all.
  ASSERT_EQ(
      reward_map(dir / "pushes.csv", dir / "d", options + " --bootstrap 0")
          .exit_code,
      0);
  const auto none = read_json(dir / "d" / "best.json")["visual"]["subgrid"];
  EXPECT_TRUE(none["theta_ci"].is_null());
  EXPECT_NE(none["ci_reason"].get<std::string>().find("--bootstrap 0"),
            std::string::npos);
  const auto one =
      reward_map(dir / "pushes.csv", dir / "e", options + " --bootstrap 1");
  EXPECT_EQ(one.exit_code, 2);
  EXPECT_NE(one.output.find("--bootstrap 1"), std::string::npos);
}

TEST(RewardMap, OneMapPerDistanceUnlessOneIsPicked) {
  const fs::path dir = test::fresh_dir("rm-distances");
  std::string text = kHandTable;
  // The same five pushes again at 8 mm.
  std::string rows = text.substr(text.find('\n') + 1);
  for (size_t p = 0; (p = rows.find(",4,", p)) != std::string::npos; p += 3) {
    rows.replace(p, 3, ",8,");
  }
  test::write_text(dir / "pushes.csv", text + rows);
  const auto r = reward_map(dir / "pushes.csv", dir / "all", kHandOptions);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* d : {"distance_4mm", "distance_8mm"}) {
    for (const char* f :
         {"reward_grid.csv", "best.json", "haptic_reward.png",
          "visual_reward.png", "combined_reward.png", "rotation_axes.png"}) {
      EXPECT_TRUE(fs::exists(dir / "all" / d / f)) << d << "/" << f;
    }
    EXPECT_EQ(read_json(dir / "all" / d / "best.json")["pushes"]["total"], 5);
  }
  // The covariance diagram covers both distances, P_l among its columns.
  EXPECT_FALSE(fs::exists(dir / "all" / "reward_grid.csv"));
  EXPECT_GE(read_csv((dir / "all" / "correlation.csv").string())
                .column("distance_mm"),
            0);
  // --distance: exactly the single-map names of docs/cli.md.
  const auto one = reward_map(dir / "pushes.csv", dir / "one",
                              std::string(kHandOptions) + " --distance 8");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  EXPECT_TRUE(fs::exists(dir / "one" / "reward_grid.csv"));
  EXPECT_FALSE(fs::exists(dir / "one" / "distance_8mm"));
  EXPECT_EQ(read_json(dir / "one" / "best.json")["distance_mm"], 8.0);
}

// ---- generated sessions -------------------------------------------------

// R_total of docs/methods.md section 2 with the thesis settings, written out
// here independently of lib/rewards.
double true_total(const std::string& manipulation, double pk1, double pk2,
                  double pk4, const Eigen::Vector3d& vr) {
  const bool pitch = manipulation == "pitch";
  const double r1 = pitch ? 40 : 20, r2 = pitch ? -20 : 10;
  const double w1 = pitch ? 40 : 20, w2 = 20, w4 = 10;
  const double rh =
      -std::sqrt(std::pow((pk1 - r1) / w1, 2) + std::pow((pk2 - r2) / w2, 2) +
                 std::pow(pk4 / w4, 2));
  const double rv = pitch ? -vr.y() : -vr.z();
  return rh + (pitch ? 0.5 : 20.0) * rv;
}

Cell argmax(const std::map<Cell, double>& cells) {
  auto best = cells.begin();
  for (auto it = cells.begin(); it != cells.end(); ++it) {
    if (it->second > best->second) best = it;
  }
  return best->first;
}

// How far the best cell is ahead of the second.
double margin(const std::map<Cell, double>& cells) {
  std::vector<double> v;
  for (const auto& [cell, value] : cells) v.push_back(value);
  std::sort(v.rbegin(), v.rend());
  return v.size() > 1 ? v[0] - v[1] : INFINITY;
}

// The session's true rewards: each cell's drawn push (the generator's
// outcome before measurement noise, from the same seed as the table).
std::map<Cell, double> drawn_rewards(const std::string& manipulation,
                                     uint64_t seed) {
  SynthOptions o;
  o.experiment = "multi-direction";
  o.manipulation = manipulation;
  o.seed = seed;
  const Protocol protocol = synth_protocol(o);
  std::mt19937_64 rng(o.seed);  // as generate_table draws them
  const Timeline timeline(protocol, o.duration_scale, o.variation, rng);
  std::map<Cell, double> cells;
  for (const ScheduledPush& p : timeline.pushes()) {
    const PushOutcome& r = p.outcome;
    cells[{p.plan.theta_deg, p.plan.alpha_deg}] =
        true_total(manipulation, r.pk1, r.pk2, r.pk4, r.rotation_vector);
  }
  return cells;
}

// The best cell of the noise-free laws (variation 0).
Cell law_best(const std::string& manipulation) {
  const Protocol protocol = make_protocol("multi-direction", manipulation);
  std::map<Cell, double> cells;
  for (const PlannedPush& p : protocol.pushes) {
    const LawValues v =
        law_values(protocol, p.theta_deg, p.alpha_deg, p.distance_mm);
    const Eigen::Vector3d axis(protocol.expected_axis[0],
                               protocol.expected_axis[1],
                               protocol.expected_axis[2]);
    // V_r . V_r' = delta (rad) by construction of the motion model.
    const Eigen::Vector3d vr = axis * (v.delta_deg * M_PI / 180);
    cells[{p.theta_deg, p.alpha_deg}] =
        true_total(manipulation, v.pk1, v.pk2, v.pk4, vr);
  }
  return argmax(cells);
}

fs::path table_only(const std::string& name, const std::string& args) {
  const fs::path dir = test::fresh_dir(name);
  const auto r = test::run(test::pushlab() + " synth multi-direction " +
                           "--table-only -q " + args + " -o " + q(dir));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return dir / "pushes.csv";
}

// Every pK' member keeps the best combined cell within one grid step and an
// R_H local maximum within one step of it: the thesis's finding that "at
// least a bump is located around" the best direction in every sub-figure.
void expect_stable_sensitivity(const fs::path& out) {
  const CsvTable s = read_csv((out / "sensitivity.csv").string());
  ASSERT_EQ(s.rows.size(), 8u);
  long same = 0;
  for (size_t r = 0; r < s.rows.size(); ++r) {
    EXPECT_LE(s.integer(r, s.require_column("combined_shift_cells")), 1)
        << s.rows[r][0];
    EXPECT_EQ(s.integer(r, s.require_column("haptic_max_near_base_best")), 1)
        << s.rows[r][0];
    same += s.integer(r, s.require_column("combined_moved")) == 0;
  }
  EXPECT_GE(same, 6);  // and most members keep the very cell
}

TEST(RewardMapSessions, NoiseFreeLawsGiveTheThesisBestDirections) {
  // Variation 0, noise 0: the table holds the laws themselves.
  for (const std::string m : {"pitch", "yaw"}) {
    const fs::path table =
        table_only("rm-laws-" + m,
                   "--manipulation " + m + " --variation 0 --noise 0 --seed 5");
    const fs::path out = table.parent_path() / "out";
    const auto r = reward_map(table, out, "--manipulation " + m + " -q");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const Cell expected = m == "pitch" ? Cell{90, -30} : Cell{-30, 15};
    EXPECT_EQ(law_best(m), expected) << m;  // the generator's design
    EXPECT_EQ(best_cell(out, "combined"), expected) << m;
  }
}

TEST(RewardMapSessions, TableOnlyBestIsTheSessionsTrueBest) {
  // A table's measurement noise moves R_total by ~0.03 (pk4 +-0.3 counts
  // over w = 10; for yaw also V_z +-0.5 mrad times w_V = 20), so where the
  // drawn best leads the second cell by less than about twice that, the
  // measured best may be either: over seeds 1..30 it was the true one in 20
  // pitch and 25 yaw tables, each miss a neighbouring cell of a session
  // whose true best led by < 0.07. The seeds here lead by > 0.09.
  for (const std::string m : {"pitch", "yaw"}) {
    const uint64_t seed = m == "pitch" ? 1 : 8;
    const auto truth = drawn_rewards(m, seed);
    EXPECT_GT(margin(truth), 0.09) << m;
    const fs::path table =
        table_only("rm-table-" + m,
                   "--manipulation " + m + " --seed " + std::to_string(seed));
    const fs::path out = table.parent_path() / "out";
    const auto r =
        reward_map(table, out, "--manipulation " + m + " --sensitivity -q");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(best_cell(out, "combined"), argmax(truth)) << m;
    expect_stable_sensitivity(out);
  }
}

TEST(RewardMapSessions, ExtractedPitchSessionBestIsTheTrueBest) {
  // The first 24 pushes of the pitch protocol (theta 60..105, all alpha):
  // (90, -30) stays inside the grid; 5 fps, short pairs, for a cheap test.
  const fs::path session = test::generated_session(
      "reward-map-pitch",
      "multi-direction --manipulation pitch --pushes 24 --fps 5 "
      "--duration-scale 0.2 --resolution 320x240 --seed 3");
  const fs::path dir = test::fresh_dir("rm-extracted");
  const auto e = test::run(test::pushlab() + " extract " + q(session) +
                           " -q -o " + q(dir / "extract"));
  ASSERT_EQ(e.exit_code, 0) << e.output;
  const auto r = reward_map(dir / "extract" / "pushes.csv", dir / "map",
                            "--manipulation pitch --sensitivity -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;

  // The true best from the generator's truth/pushes.csv (noise-free
  // features of every push), matched to the commands by push_id.
  const CsvTable truth = read_csv((session / "truth" / "pushes.csv").string());
  const CsvTable log = read_csv((session / "pushes.csv").string());
  std::map<long long, Cell> command;
  for (size_t i = 0; i < log.rows.size(); ++i) {
    command[log.integer(i, log.require_column("push_id"))] = {
        log.number(i, log.require_column("theta_deg")),
        log.number(i, log.require_column("alpha_deg"))};
  }
  std::map<Cell, double> cells;
  for (size_t i = 0; i < truth.rows.size(); ++i) {
    auto f = [&](const char* c) {
      return truth.number(i, truth.require_column(c));
    };
    cells[command.at(truth.integer(i, truth.require_column("push_id")))] =
        true_total("pitch", f("pk1"), f("pk2"), f("pk4"),
                   Eigen::Vector3d(f("vr_x"), f("vr_y"), f("vr_z")));
  }
  ASSERT_EQ(cells.size(), 24u);
  EXPECT_EQ(argmax(cells), (Cell{90, -30}));
  // Extraction errors (pk ~1 counts/s, V_r ~0.2 deg) move R_total by a few
  // hundredths; the true best leads by more.
  EXPECT_GT(margin(cells), 0.05);
  EXPECT_EQ(best_cell(dir / "map", "combined"), argmax(cells));
  expect_stable_sensitivity(dir / "map");
}

}  // namespace
}  // namespace pushlab
