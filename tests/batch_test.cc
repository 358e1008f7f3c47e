// pushlab batch and pushlab merge (issue 6): an archive of generated
// sessions plus a broken one (bad YAML) and a half-broken one (a BioTac log
// with a gap) into one report; resuming; shards joined by merge; the page
// opened in headless Chromium.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <thread>

#include "pushlab/io/csv_reader.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

// The archive: thesis timing (pk1..pk3 hold their tolerances only at the
// thesis's durations), 10 fps and few pushes to keep it short.
struct ArchiveSession {
  const char* path;  // below archive/
  const char* recipe;
};
constexpr ArchiveSession kSessions[] = {
    {"lab-a/hd", "hybrid-direction --pushes 9 --fps 10 --seed 21"},
    {"lab-a/mdir", "multi-direction --pushes 12 --fps 10 --seed 24"},
    {"lab-b/md", "multi-distance --pushes 7 --fps 10 --seed 22"},
};
// Push 1 of lab-b/md-gap loses the BioTac samples in this span (its feature
// window is [t_start, t_start + 7] s).
constexpr double kGapFrom = 1.0, kGapTo = 2.5;

const std::vector<std::string> kIds{"broken", "lab-a__hd", "lab-a__mdir",
                                    "lab-b__md", "lab-b__md-gap"};

std::string batch_in(const fs::path& cwd, const std::string& args) {
  return "cd " + test::q(cwd) + " && " + test::pushlab() + " batch " + args;
}

// Sessions, the broken copies, and one batch run over them, made once:
// ROOT/archive/..., ROOT/report/, ROOT/batch_output.txt, ROOT/exit_code.
fs::path batch_root() {
  std::string key;
  for (const auto& s : kSessions) key += std::string(s.recipe) + ";";
  return test::shared_dir(
      "shared", "batch-archive", key, [](const fs::path& root) {
        const fs::path archive = root / "archive";
        for (const auto& s : kSessions) {
          const fs::path from = test::generated_session(
              std::string("batch-") + fs::path(s.path).filename().string(),
              s.recipe);
          fs::create_directories((archive / s.path).parent_path());
          fs::copy(from, archive / s.path, fs::copy_options::recursive);
        }
        // Bad YAML: an unclosed flow sequence on line 3.
        fs::copy(archive / "lab-a/hd", archive / "broken",
                 fs::copy_options::recursive);
        std::string yaml = test::read_text(archive / "broken/session.yaml");
        const size_t line3 = yaml.find('\n', yaml.find('\n') + 1) + 1;
        yaml.insert(line3, "tag: [unclosed\n");
        test::write_text(archive / "broken/session.yaml", yaml);
        // A gap in the BioTac log inside push 1's window.
        const fs::path gap = archive / "lab-b/md-gap";
        fs::copy(archive / "lab-b/md", gap, fs::copy_options::recursive);
        const CsvTable pushes = read_csv((gap / "pushes.csv").string());
        const double t1 = pushes.number(1, pushes.require_column("t_start"));
        std::istringstream in(test::read_text(gap / "biotac.csv"));
        std::string line, kept;
        std::getline(in, line);
        kept += line + "\n";
        while (std::getline(in, line)) {
          const double t = std::stod(line.substr(0, line.find(',')));
          if (t > t1 + kGapFrom && t < t1 + kGapTo) continue;
          kept += line + "\n";
        }
        test::write_text(gap / "biotac.csv", kept);

        const test::RunResult r =
            test::run(batch_in(root, "archive -o report"));
        test::write_text(root / "batch_output.txt", r.output);
        test::write_text(root / "exit_code", std::to_string(r.exit_code));
      });
}

struct Summary {
  std::vector<std::string> header;
  std::map<std::string, std::map<std::string, std::string>> rows;  // by id
  std::vector<std::string> order;
};

Summary read_summary(const fs::path& file) {
  const CsvTable t = read_csv(file.string());
  Summary s;
  s.header = t.header;
  for (const auto& row : t.rows) {
    std::map<std::string, std::string> cells;
    for (size_t c = 0; c < t.header.size(); ++c) cells[t.header[c]] = row[c];
    s.order.push_back(cells["session"]);
    s.rows[cells["session"]] = cells;
  }
  return s;
}

double num(const std::map<std::string, std::string>& row,
           const std::string& column) {
  const auto it = row.find(column);
  EXPECT_TRUE(it != row.end() && !it->second.empty()) << column;
  return it == row.end() || it->second.empty() ? NAN : std::stod(it->second);
}

// Ordinary least squares slope of y on x over the rows with both values.
double ols_slope(const CsvTable& t, const char* x_col, const char* y_col) {
  const int xc = t.require_column(x_col), yc = t.require_column(y_col);
  std::vector<double> x, y;
  for (size_t r = 0; r < t.rows.size(); ++r) {
    const auto xv = t.optional_number(r, xc), yv = t.optional_number(r, yc);
    if (xv && yv) {
      x.push_back(*xv);
      y.push_back(*yv);
    }
  }
  double mx = 0, my = 0;
  for (size_t i = 0; i < x.size(); ++i)
    mx += x[i] / x.size(), my += y[i] / x.size();
  double sxy = 0, sxx = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
  }
  return sxy / sxx;
}

TEST(Batch, BrokenSessionIsReportedAndTheOthersCompleteCorrectly) {
  const fs::path root = batch_root();
  const fs::path report = root / "report";
  const std::string output = test::read_text(root / "batch_output.txt");
  EXPECT_EQ(test::read_text(root / "exit_code"), "1") << output;
  // yaml-cpp names the line where it notices the unclosed sequence.
  EXPECT_TRUE(std::regex_search(
      output, std::regex("FAILED     broken: archive/broken/session.yaml:[34]: "
                         "YAML syntax error")))
      << output;
  EXPECT_NE(output.find("batch: 5 sessions, 4 ok (0 unchanged), 1 failed"),
            std::string::npos)
      << output;

  const Summary s = read_summary(report / "summary.csv");
  EXPECT_EQ(s.order, kIds);
  const auto& broken = s.rows.at("broken");
  EXPECT_EQ(broken.at("status"), "failed");
  EXPECT_EQ(broken.at("error").rfind("archive/broken/session.yaml:", 0), 0u)
      << broken.at("error");
  EXPECT_EQ(broken.at("pushes"), "");  // nothing made up for it
  EXPECT_NE(test::read_text(report / "broken/log.txt").find(broken.at("error")),
            std::string::npos);

  for (const std::string& id : kIds) {
    if (id == "broken") continue;
    SCOPED_TRACE(id);
    const auto& row = s.rows.at(id);
    EXPECT_EQ(row.at("status"), "ok");
    EXPECT_EQ(row.at("error"), "");
    const fs::path out = report / id / "extract";
    const fs::path session = root / row.at("dir");
    ASSERT_TRUE(fs::exists(report / id / "log.txt"));
    // Counts recomputed here from the session and its extraction.
    const CsvTable commanded = read_csv((session / "pushes.csv").string());
    const CsvTable got = read_csv((out / "pushes.csv").string());
    EXPECT_EQ(num(row, "pushes"), commanded.rows.size());
    long usable = 0, slips = 0;
    for (size_t r = 0; r < got.rows.size(); ++r) {
      const auto flag = [&](const char* c) {
        return got.optional_number(r, got.require_column(c)).value_or(0) == 1;
      };
      slips += flag("slip");
      usable += flag("haptic_ok") && flag("visual_ok") && !flag("slip");
    }
    EXPECT_EQ(num(row, "usable"), usable);
    EXPECT_EQ(num(row, "slips"), slips);
    const CsvTable track = read_csv((out / "track.csv").string());
    const CsvTable frames =
        read_csv((session / "truth" / "frames.csv").string());
    EXPECT_EQ(num(row, "frames"), frames.rows.size());
    long detected = 0;
    for (size_t r = 0; r < track.rows.size(); ++r) {
      detected += track.rows[r][track.require_column("detected")] == "1";
    }
    EXPECT_NEAR(num(row, "detected_frac"),
                static_cast<double>(detected) / track.rows.size(), 1e-9);
    // Correct against the generator's truth.
    const test::RunResult check =
        test::run(test::pushlab() + " check " + test::q(out) + " --session " +
                  test::q(session));
    if (id == "lab-b__md-gap") {
      // Push 1 has no haptic features; everything else meets the targets.
      const int ok = got.require_column("haptic_ok");
      for (size_t r = 0; r < got.rows.size(); ++r) {
        EXPECT_EQ(got.rows[r][ok], r == 1 ? "0" : "1") << "push " << r;
      }
      EXPECT_EQ(got.rows[1][got.require_column("pk1")], "");
      EXPECT_NE(check.output.find("push 1: pk1 pk2 pk3 pk4 empty"),
                std::string::npos)
          << check.output;
      EXPECT_EQ(usable, static_cast<long>(got.rows.size()) - 1 - slips);
      // Batch gives what extract on its own gives.
      const fs::path alone = test::fresh_dir("batch-alone") / "out";
      const test::RunResult e =
          test::run(test::pushlab() + " extract " + test::q(session) +
                    " -q -o " + test::q(alone));
      ASSERT_EQ(e.exit_code, 0) << e.output;
      EXPECT_EQ(test::read_text(alone / "pushes.csv"),
                test::read_text(out / "pushes.csv"));
      EXPECT_EQ(test::read_text(alone / "track.csv"),
                test::read_text(out / "track.csv"));
    } else {
      EXPECT_EQ(check.exit_code, 0) << check.output;
      EXPECT_NE(check.output.find("result       PASS"), std::string::npos);
    }
  }

  // The analyses each experiment calls for, and their numbers in the row.
  EXPECT_TRUE(fs::exists(report / "lab-a__mdir/reward-map/best.json"));
  EXPECT_FALSE(fs::exists(report / "lab-a__mdir/fit"));
  EXPECT_FALSE(fs::exists(report / "lab-b__md/reward-map"));
  const nlohmann::json best = nlohmann::json::parse(
      test::read_text(report / "lab-a__mdir/reward-map/best.json"));
  const auto& mdir = s.rows.at("lab-a__mdir");
  EXPECT_EQ(num(mdir, "best_theta_deg"),
            best["combined"]["grid"]["theta_deg"].get<double>());
  EXPECT_EQ(num(mdir, "best_alpha_deg"),
            best["combined"]["grid"]["alpha_deg"].get<double>());
  EXPECT_NEAR(num(mdir, "best_r_total"),
              best["combined"]["grid"]["value"].get<double>(), 1e-8);

  const auto& md = s.rows.at("lab-b__md");
  const CsvTable md_pushes =
      read_csv((report / "lab-b__md/extract/pushes.csv").string());
  EXPECT_NEAR(num(md, "delta_slope"),
              ols_slope(md_pushes, "distance_mm", "delta_deg"), 1e-7);
  EXPECT_NEAR(num(md, "pk1_slope"), ols_slope(md_pushes, "distance_mm", "pk1"),
              1e-6);
  EXPECT_LT(num(md, "delta_slope_ci_low"), num(md, "delta_slope"));
  EXPECT_GT(num(md, "delta_slope_ci_high"), num(md, "delta_slope"));
  // The generator's law, delta = 0.61 P_l - 0.36 (docs/methods.md 3).
  EXPECT_NEAR(num(md, "delta_slope"), 0.61, 0.61 * 0.1);

  const auto& hd = s.rows.at("lab-a__hd");
  EXPECT_NEAR(num(hd, "phase_deg"), 12.6, 3.0);  // delta = 5.1 cos(a - 12.6)
  EXPECT_NEAR(num(hd, "amplitude_deg"), 5.1, 5.1 * 0.1);
  EXPECT_EQ(hd.at("pk1_slope"), "");  // one distance: no distance law
}

// A session whose expected axis is not the thesis's: batch must compute R_V
// and the best cell about the session's axis, as reward-map --axis does by
// hand, and extract's delta_deg about the same axis.
TEST(Batch, SessionAxisReachesTheRewardMap) {
  const fs::path dir = test::fresh_dir("batch-axis");
  const fs::path session = dir / "archive" / "tilted";
  fs::create_directories(session.parent_path());
  fs::copy(test::generated_session(
               "batch-mdir", "multi-direction --pushes 12 --fps 10 --seed 24"),
           session, fs::copy_options::recursive);
  std::string yaml = test::read_text(session / "session.yaml");
  const std::regex axis_line("expected_axis: \\[[^\\]]*\\]");
  ASSERT_TRUE(std::regex_search(yaml, axis_line)) << yaml;
  yaml = std::regex_replace(yaml, axis_line, "expected_axis: [0, 0.6, -0.8]");
  test::write_text(session / "session.yaml", yaml);

  const test::RunResult r = test::run(batch_in(dir, "archive -o report -j 2"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path pushes = dir / "report/tilted/extract/pushes.csv";
  const test::RunResult by_hand = test::run(
      test::pushlab() + " reward-map " + test::q(pushes) +
      " --manipulation yaw --axis 0,0.6,-0.8 -q -o " + test::q(dir / "hand"));
  ASSERT_EQ(by_hand.exit_code, 0) << by_hand.output;
  EXPECT_EQ(test::read_text(dir / "report/tilted/reward-map/reward_grid.csv"),
            test::read_text(dir / "hand/reward_grid.csv"));
  const nlohmann::json batch_best = nlohmann::json::parse(
      test::read_text(dir / "report/tilted/reward-map/best.json"));
  const nlohmann::json hand_best =
      nlohmann::json::parse(test::read_text(dir / "hand/best.json"));
  for (const char* kind : {"visual", "combined"}) {
    SCOPED_TRACE(kind);
    EXPECT_EQ(batch_best[kind]["grid"], hand_best[kind]["grid"]);
  }

  // Independently: R_V = V_r . V_r' per push, its cell means, their best.
  const CsvTable t = read_csv(pushes.string());
  const double axis[3] = {0, 0.6, -0.8};
  std::map<std::pair<double, double>, std::pair<double, int>> cells;
  double tilted_sum = 0, thesis_sum = 0;
  int n = 0;
  for (size_t row = 0; row < t.rows.size(); ++row) {
    const auto x = t.optional_number(row, t.require_column("vr_x"));
    const auto y = t.optional_number(row, t.require_column("vr_y"));
    const auto z = t.optional_number(row, t.require_column("vr_z"));
    if (!x || !y || !z) continue;
    const double r_v = *x * axis[0] + *y * axis[1] + *z * axis[2];
    const auto delta = t.optional_number(row, t.require_column("delta_deg"));
    ASSERT_TRUE(delta);
    EXPECT_NEAR(*delta, r_v * 180 / M_PI, 1e-6 + 1e-6 * std::fabs(*delta));
    auto& cell = cells[{t.number(row, t.require_column("theta_deg")),
                        t.number(row, t.require_column("alpha_deg"))}];
    cell.first += r_v;
    ++cell.second;
    tilted_sum += r_v;
    thesis_sum += -*z;
    ++n;
  }
  ASSERT_GT(n, 0);
  // The axis matters here: the thesis's axis would give other rewards.
  EXPECT_GT(std::fabs(tilted_sum - thesis_sum) / n, 1e-3);
  double best = -INFINITY;
  std::pair<double, double> best_cell;
  for (const auto& [cell, sum] : cells) {
    if (sum.first / sum.second > best) {
      best = sum.first / sum.second;
      best_cell = cell;
    }
  }
  const auto& grid = batch_best["visual"]["grid"];
  EXPECT_EQ(grid["theta_deg"].get<double>(), best_cell.first);
  EXPECT_EQ(grid["alpha_deg"].get<double>(), best_cell.second);
  EXPECT_NEAR(grid["value"].get<double>(), best, 1e-9);
}

// Table 4.2 through batch: the enhanced and the virtual-frame session of one
// group are compared; a group without its pair is listed, not compared.
TEST(Batch, GroupsPairEnhancedWithVirtualFrameSessions) {
  const fs::path dir = test::fresh_dir("batch-groups");
  const std::pair<const char*, const char*> sessions[] = {
      {"enh",
       "enhanced --fps 10 --duration-scale 0.25 --resolution 320x240 --seed 41 "
       "--group box-a"},
      {"vf",
       "virtual-frame --fps 10 --duration-scale 0.25 --resolution 320x240 "
       "--seed 42 --group box-a"},
      {"lonely",
       "enhanced --pushes 4 --fps 10 --duration-scale 0.25 --resolution "
       "320x240 --seed 43 --group box-b"},
  };
  for (const auto& [name, recipe] : sessions) {
    fs::create_directories(dir / "archive");
    fs::copy(test::generated_session(std::string("batch-") + name, recipe),
             dir / "archive" / name, fs::copy_options::recursive);
  }
  const test::RunResult r = test::run(batch_in(dir, "archive -o report -j 2"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const CsvTable groups = read_csv((dir / "report/groups.csv").string());
  ASSERT_EQ(groups.rows.size(), 2u);
  const auto at = [&](size_t row, const char* column) {
    return groups.rows[row][groups.require_column(column)];
  };
  EXPECT_EQ(at(0, "group"), "box-a");
  EXPECT_EQ(at(0, "enhanced"), "enh");
  EXPECT_EQ(at(0, "virtual_frame"), "vf");
  EXPECT_EQ(at(0, "status"), "ok");
  EXPECT_EQ(at(1, "group"), "box-b");
  EXPECT_EQ(at(1, "status"), "not compared");
  EXPECT_EQ(at(1, "error"), "no virtual-frame session in the group");
  EXPECT_EQ(at(1, "enhanced_max_rotation_deg"), "");

  // Independently: each sequence's largest |delta|, averaged over sequences.
  for (const auto& [id, table] :
       {std::pair<std::string, std::string>{"enh", "enhanced"},
        {"vf", "virtual_frame"}}) {
    SCOPED_TRACE(id);
    const CsvTable t =
        read_csv((dir / "report" / id / "extract/pushes.csv").string());
    std::map<long, double> largest;
    for (size_t row = 0; row < t.rows.size(); ++row) {
      const auto delta = t.optional_number(row, t.require_column("delta_deg"));
      if (!delta) continue;
      double& m = largest[static_cast<long>(
          t.number(row, t.require_column("sequence")))];
      m = std::max(m, std::fabs(*delta));
    }
    ASSERT_EQ(largest.size(), 2u);
    const double mean =
        (largest.begin()->second + largest.rbegin()->second) / 2;
    EXPECT_NEAR(std::stod(at(0, (table + "_max_rotation_deg").c_str())), mean,
                1e-6 * mean);
  }
  // The generator's maxima (Table 4.2): enhanced 18 deg, virtual frame 12.
  EXPECT_NEAR(std::stod(at(0, "enhanced_max_rotation_deg")), 18, 2);
  EXPECT_NEAR(std::stod(at(0, "virtual_frame_max_rotation_deg")), 12, 2);
  EXPECT_TRUE(fs::exists(dir / "report" / at(0, "dir") / "fit/fits.csv"));
  EXPECT_NE(test::read_text(dir / "report/index.html")
                .find("Enhanced vs virtual frame (Table 4.2)"),
            std::string::npos);
}

TEST(Batch, RerunRecomputesNothingUntilAnInputChangesOrForce) {
  const fs::path root = batch_root();
  const fs::path copy = test::fresh_dir("batch-rerun");
  fs::copy(root / "archive", copy / "archive", fs::copy_options::recursive);
  fs::copy(root / "report", copy / "report", fs::copy_options::recursive);
  const fs::path pushes = copy / "report/lab-b__md/extract/pushes.csv";
  const auto stamp = fs::last_write_time(pushes);
  const std::string summary = test::read_text(copy / "report/summary.csv");

  test::RunResult r = test::run(batch_in(copy, "archive -o report"));
  EXPECT_EQ(r.exit_code, 1) << r.output;  // broken is still broken
  EXPECT_NE(r.output.find("4 ok (4 unchanged), 1 failed"), std::string::npos)
      << r.output;
  for (const char* id :
       {"lab-a__hd", "lab-a__mdir", "lab-b__md", "lab-b__md-gap"}) {
    EXPECT_NE(r.output.find(std::string("unchanged  ") + id), std::string::npos)
        << id;
  }
  EXPECT_EQ(fs::last_write_time(pushes), stamp);
  EXPECT_EQ(test::read_text(copy / "report/summary.csv"), summary);

  // A changed input is recomputed, and only that session.
  const fs::path yaml = copy / "archive/lab-b/md-gap/session.yaml";
  test::write_text(yaml, test::read_text(yaml) + "# edited\n");
  r = test::run(batch_in(copy, "archive -o report"));
  EXPECT_NE(r.output.find("ok         lab-b__md-gap"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("4 ok (3 unchanged), 1 failed"), std::string::npos)
      << r.output;
  EXPECT_EQ(fs::last_write_time(pushes), stamp);

  // --force recomputes an unchanged session (shard 4/5 is lab-b__md alone).
  r = test::run(batch_in(copy, "archive -o report --shard 4/5 --force"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("ok         lab-b__md ("), std::string::npos)
      << r.output;
  EXPECT_NE(fs::last_write_time(pushes), stamp);
}

TEST(Batch, ThreeShardsMergeToTheSummaryOfOneRun) {
  const fs::path root = batch_root();
  const fs::path dir = test::fresh_dir("batch-shards");
  // The same relative session paths as the one run, through a link.
  fs::create_directory_symlink(root / "archive", dir / "archive");
  std::set<std::string> seen;
  for (int i = 1; i <= 3; ++i) {
    const std::string shard = std::to_string(i) + "/3";
    const test::RunResult r = test::run(batch_in(
        dir, "archive -o shard" + std::to_string(i) + " --shard " + shard));
    EXPECT_LE(r.exit_code, 1) << r.output;
    const Summary s =
        read_summary(dir / ("shard" + std::to_string(i)) / "summary.csv");
    // Every third session of the sorted list.
    std::vector<std::string> expected;
    for (size_t k = i - 1; k < kIds.size(); k += 3) expected.push_back(kIds[k]);
    EXPECT_EQ(s.order, expected) << shard;
    seen.insert(s.order.begin(), s.order.end());
  }
  EXPECT_EQ(seen.size(), kIds.size());
  const test::RunResult m =
      test::run("cd " + test::q(dir) + " && " + test::pushlab() +
                " merge shard1 shard2 shard3 -o merged");
  EXPECT_EQ(m.exit_code, 1) << m.output;  // it holds the failed session
  EXPECT_EQ(test::read_text(dir / "merged/summary.csv"),
            test::read_text(root / "report/summary.csv"));
  EXPECT_EQ(test::read_text(dir / "merged/index.html"),
            test::read_text(root / "report/index.html"));
  for (const std::string& id : kIds) {
    EXPECT_TRUE(fs::exists(dir / "merged" / id / "log.txt")) << id;
  }
  // Shards that overlap are refused, naming the session.
  const test::RunResult twice =
      test::run("cd " + test::q(dir) + " && " + test::pushlab() +
                " merge shard1 shard1 -o twice");
  EXPECT_EQ(twice.exit_code, 2) << twice.output;
  EXPECT_NE(twice.output.find("session 'broken' is in both shard1 and shard1"),
            std::string::npos)
      << twice.output;
}

// Loads the page in an iframe of a checker page and reports, into the DOM
// that --dump-dom prints, every image that did not load and every link
// whose target is missing.
std::string checker_page(const fs::path& index) {
  return R"(<!DOCTYPE html><html><head><meta charset="utf-8"></head><body>
<iframe id="f" src=")" +
         ("file://" + index.string()) +
         R"(" width="1400" height="900"></iframe>
<script>
function exists(url) {
  try { const x = new XMLHttpRequest(); x.open('GET', url, false); x.send();
        return x.status === 200 || (x.status === 0 && x.responseText.length > 0); }
  catch (e) { return false; }
}
document.getElementById('f').addEventListener('load', () => {
  const d = document.getElementById('f').contentDocument;
  const r = {images: 0, bad_images: [], links: 0, bad_links: []};
  for (const i of d.images) { r.images++;
    if (!(i.complete && i.naturalWidth > 0)) r.bad_images.push(i.getAttribute('src')); }
  for (const a of d.querySelectorAll('a[href]')) { r.links++;
    const h = a.getAttribute('href');
    if (h.startsWith('#')) { if (!d.getElementById(decodeURIComponent(h.slice(1)))) r.bad_links.push(h); }
    else if (!exists(a.href)) r.bad_links.push(h); }
  const p = document.createElement('pre'); p.id = 'result';
  p.textContent = JSON.stringify(r); document.body.appendChild(p);
});
</script></body></html>
)";
}

struct PageCheck {
  nlohmann::json result;
  std::vector<std::string> console;  // console messages of any page
};

std::string chromium(const std::string& args) {
  return "chromium --headless --no-sandbox --disable-gpu "
         "--disable-background-networking --allow-file-access-from-files "
         "--enable-logging=stderr --v=0 --virtual-time-budget=20000 " +
         args;
}

PageCheck check_page(const fs::path& index, const fs::path& work) {
  test::write_text(work / "check.html", checker_page(index));
  const test::RunResult r = test::run(chromium(
      "--dump-dom " + test::q("file://" + (work / "check.html").string())));
  PageCheck c;
  const std::regex result("<pre id=\"result\">(.*)</pre>");
  std::smatch m;
  if (std::regex_search(r.output, m, result)) {
    c.result = nlohmann::json::parse(m[1].str());
  } else {
    ADD_FAILURE() << "no result from Chromium:\n" << r.output;
  }
  std::istringstream lines(r.output);
  for (std::string line; std::getline(lines, line);) {
    if (line.find(":CONSOLE") != std::string::npos) c.console.push_back(line);
  }
  return c;
}

TEST(Batch, IndexHtmlLoadsInHeadlessChromium) {
  const fs::path root = batch_root();
  const fs::path work = test::fresh_dir("batch-html");
  fs::copy(root / "report", work / "report", fs::copy_options::recursive);
  const fs::path index = work / "report/index.html";
  const std::string html = test::read_text(index);
  // Self-contained: nothing from the network, no script.
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  // Failures first.
  EXPECT_LT(html.find("id=\"s-broken\""), html.find("id=\"s-lab-a__hd\""));

  // Every figure of every session is on the page as a thumbnail.
  long figures = 0;
  for (const auto& e : fs::recursive_directory_iterator(work / "report")) {
    const std::string p = e.path().string();
    if (e.path().extension() == ".png" &&
        p.find("/thumbs/") == std::string::npos) {
      ++figures;
    }
  }
  const PageCheck c = check_page(index, work);
  EXPECT_EQ(c.result.value("images", -1), figures);
  EXPECT_GE(figures, 4 + 3 + 3 + 3 + 3);
  EXPECT_TRUE(c.result["bad_images"].empty()) << c.result.dump();
  EXPECT_TRUE(c.result["bad_links"].empty()) << c.result.dump();
  EXPECT_GT(c.result.value("links", 0), figures);
  EXPECT_TRUE(c.console.empty()) << c.console.front();

  const fs::path shot = work / "index.png";
  const test::RunResult s = test::run(
      chromium("--window-size=1400,2400 --screenshot=" + test::q(shot) + " " +
               test::q("file://" + index.string())));
  EXPECT_TRUE(fs::exists(shot) && fs::file_size(shot) > 10000) << s.output;
  std::printf("screenshot: %s\n", shot.c_str());

  // The checker sees a missing image, a dead link and a console message.
  std::string bad = html;
  const auto swap = [&bad](const std::string& from, const std::string& to) {
    const size_t at = bad.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    bad.replace(at, from.size(), to);
  };
  swap("thumbs/extract_signals.png", "thumbs/no_such.png");
  swap("href=\"summary.csv\"", "href=\"no_such.csv\"");
  swap("<body>", "<body><script>console.log('x')</script>");
  test::write_text(work / "report/bad.html", bad);
  const PageCheck b = check_page(work / "report/bad.html", work);
  EXPECT_EQ(b.result["bad_images"].size(), 1u) << b.result.dump();
  EXPECT_EQ(b.result["bad_links"].size(), 1u) << b.result.dump();
  EXPECT_EQ(b.console.size(), 1u);
}

// A batch holds its report: a second run into it is exit 2 naming the first
// one's pid. Killed (with its steps) once the first session is done, it
// resumes: the run after it reuses that session, computes the other, and
// ends with the bytes of an uninterrupted run.
TEST(Batch, SecondRunIntoTheReportIsRefusedAndAKilledRunResumes) {
  const fs::path dir = test::fresh_dir("batch-resume");
  fs::create_directories(dir / "arch");
  for (const char* seed : {"1", "2"}) {
    const fs::path s = test::generated_session(
        std::string("batch-resume-") + seed,
        std::string("multi-direction --pushes 2 --resolution 320x240 "
                    "--duration-scale 0.5 --seed ") +
            seed);
    fs::copy(s, dir / "arch" / (std::string("s") + seed),
             fs::copy_options::recursive);
  }
  const fs::path report = dir / "report";
  const std::string batch = test::pushlab() + " batch " +
                            test::q(dir / "arch") + " -j 1 -o " +
                            test::q(report);
  // The uninterrupted run, moved aside: the resumed one writes the same
  // paths (which batch.json and the logs hold).
  ASSERT_EQ(test::run(batch + " -q").exit_code, 0);
  fs::rename(report, dir / "reference");

  const pid_t first = test::spawn(batch + " -q >/dev/null 2>&1");
  const auto wait_until = [first](const std::function<bool()>& ready) {
    for (int k = 0; k < 120000 && !ready(); ++k) {
      if (!test::running(first)) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return ready();
  };
  ASSERT_TRUE(wait_until([&report] {
    return !test::read_text(report / ".pushlab.lock").empty();
  }));
  const test::RunResult second = test::run(batch);
  EXPECT_EQ(second.exit_code, 2) << second.output;
  EXPECT_NE(second.output.find(
                report.string() + ": another pushlab batch (pid " +
                std::to_string(first) + ") is writing into this directory"),
            std::string::npos)
      << second.output;
  ASSERT_TRUE(
      wait_until([&report] { return fs::exists(report / "s1/batch.json"); }));
  EXPECT_TRUE(test::kill_group(first)) << "the batch ran to its end";
  EXPECT_FALSE(fs::exists(report / "s2/batch.json"));
  EXPECT_FALSE(fs::exists(report / "summary.csv"));

  const test::RunResult resumed = test::run(batch);
  EXPECT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("2 sessions, 2 ok (1 unchanged), 0 failed"),
            std::string::npos)
      << resumed.output;
  auto expected = test::snapshot(dir / "reference");
  auto got = test::snapshot(report);
  for (auto* files : {&expected, &got}) {
    files->erase("provenance.json");  // the command line and wall times
    files->erase(".pushlab.lock");
    // Every step's provenance.json holds its wall time: all else is equal.
    for (auto& [name, bytes] : *files) {
      if (fs::path(name).filename() != "provenance.json") continue;
      bytes =
          std::regex_replace(bytes, std::regex("\"wall_time_s\": [^\n]*"), "");
    }
  }
  EXPECT_GT(expected.size(), 10u);
  for (const auto& [name, bytes] : expected) {
    EXPECT_TRUE(got.count(name) && got.at(name) == bytes) << name;
  }
  EXPECT_EQ(got.size(), expected.size());
}

// The batch process's paths for a session that succeeds beside one that
// fails, on a session small enough for the sanitizer pass (the archive
// above costs ~200 s there; its test is in the Release pass only).
TEST(Batch, SmallArchiveReportsTheGoodSessionAndTheBrokenOne) {
  const fs::path dir = test::fresh_dir("batch-small");
  const fs::path from =
      test::generated_session("batch-small-md",
                              "multi-distance --pushes 6 --fps 10 --seed 31 "
                              "--duration-scale 0.25 --resolution 320x240");
  fs::create_directories(dir / "arch");
  fs::copy(from, dir / "arch/good", fs::copy_options::recursive);
  fs::copy(from, dir / "arch/bad", fs::copy_options::recursive);
  test::write_text(dir / "arch/bad/session.yaml", "pushlab_session: [\n");
  const test::RunResult r = test::run(batch_in(dir, "arch -o report"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("batch: 2 sessions, 1 ok (0 unchanged), 1 failed"),
            std::string::npos)
      << r.output;
  const Summary s = read_summary(dir / "report/summary.csv");
  EXPECT_EQ(s.order, (std::vector<std::string>{"bad", "good"}));
  EXPECT_EQ(s.rows.at("bad").at("status"), "failed");
  EXPECT_EQ(s.rows.at("bad").at("error").rfind("arch/bad/session.yaml:", 0), 0u)
      << s.rows.at("bad").at("error");
  EXPECT_EQ(s.rows.at("bad").at("pushes"), "");
  const auto& good = s.rows.at("good");
  EXPECT_EQ(good.at("status"), "ok");
  // The pushes the session commanded, all extracted.
  const CsvTable commanded = read_csv((from / "pushes.csv").string());
  const CsvTable got =
      read_csv((dir / "report/good/extract/pushes.csv").string());
  EXPECT_EQ(got.rows.size(), commanded.rows.size());
  EXPECT_EQ(num(good, "pushes"), static_cast<double>(commanded.rows.size()));
  EXPECT_TRUE(fs::exists(dir / "report/index.html"));
}

TEST(Batch, UsageErrorsExitTwoAndShardsSplitTheSortedSessions) {
  const fs::path dir = test::fresh_dir("batch-usage");
  test::RunResult r =
      test::run(test::pushlab() + " batch " + test::q(dir / "nowhere") +
                " -o " + test::q(dir / "r"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("nowhere: no such directory"), std::string::npos);
  fs::create_directories(dir / "empty/sub");
  r = test::run(test::pushlab() + " batch " + test::q(dir / "empty") + " -o " +
                test::q(dir / "r"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("no session (a directory with session.yaml) under"),
            std::string::npos)
      << r.output;
  for (const char* shard : {"0/3", "4/3", "1/0", "x", "1/3/4", "2"}) {
    r = test::run(test::pushlab() + " batch " + test::q(dir / "empty") +
                  " -o " + test::q(dir / "r") + " --shard " + shard);
    EXPECT_EQ(r.exit_code, 2) << shard;
    EXPECT_NE(r.output.find("--shard: expected i/n"), std::string::npos)
        << shard << r.output;
  }

  // Seven unreadable sessions: each fails on its own, the batch goes on;
  // shard 2/3 takes sorted positions 2 and 5.
  const std::vector<std::string> names{"g", "a", "f/x", "c", "e", "b", "d"};
  for (const std::string& n : names) {
    test::write_text(dir / "arch" / n / "session.yaml", "pushlab_session: [\n");
  }
  r = test::run(batch_in(dir, "arch -o all -j 2"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_EQ(read_summary(dir / "all/summary.csv").order,
            (std::vector<std::string>{"a", "b", "c", "d", "e", "f__x", "g"}));
  r = test::run(batch_in(dir, "arch -o two --shard 2/3"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_EQ(read_summary(dir / "two/summary.csv").order,
            (std::vector<std::string>{"b", "e"}));
  for (const auto& [id, row] : read_summary(dir / "all/summary.csv").rows) {
    EXPECT_EQ(row.at("status"), "failed");
    EXPECT_NE(row.at("error").find("arch/" +
                                   (id == "f__x" ? std::string("f/x") : id) +
                                   "/session.yaml:"),
              std::string::npos)
        << row.at("error");
  }

  // Two roots that are sessions of one name would share a report folder.
  r = test::run(batch_in(dir, "arch/a arch/f/x -o clash"));
  EXPECT_EQ(r.exit_code, 1) << r.output;  // 'a' and 'x': no clash
  test::write_text(dir / "other/a/session.yaml", "pushlab_session: [\n");
  r = test::run(batch_in(dir, "arch/a other/a -o clash"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("would both be reported as 'a'"), std::string::npos)
      << r.output;

  // A report path that is a file.
  test::write_text(dir / "a-file", "x");
  r = test::run(batch_in(dir, "arch -o a-file"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("a-file: exists and is not a directory"),
            std::string::npos)
      << r.output;

  // merge needs reports written by batch.
  r = test::run("cd " + test::q(dir) + " && " + test::pushlab() +
                " merge arch -o m");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("arch/report.json: missing"), std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace pushlab
