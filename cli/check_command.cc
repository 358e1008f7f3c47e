// pushlab check SESSION_OR_OUT [--session SESSION]: compares extracted
// features with a generated session's truth/ and prints error statistics;
// exit 1 when a tolerance is exceeded (docs/cli.md).
//
// Which files: SESSION_OR_OUT is either an extract output directory (it has
// pushes.csv; its session is --session, else the "session" option recorded
// in its provenance.json), or a session directory (it has session.yaml),
// which is then extracted in memory first, writing nothing.

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "command.h"
#include "extract.h"
#include "pushlab/features/rotation.h"
#include "pushlab/io/csv_reader.h"
#include "pushlab/io/input_error.h"
#include "usage_error.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

constexpr double kDeg = 180.0 / M_PI;

struct Tolerances {
  double delta_deg = 0.1;  // p95 of |delta error|
  double vr_deg = 1.0;     // p95 of |V_r - V_r,true| in degrees
  double trans_mm = 0.3;   // p95
  double pk_rel = 0.02;    // pk1..pk3: p95 of |err| - pk_rel |truth| ...
  double pk_abs = 0.5;     // ... at most pk_abs counts/s
  double pk4 = 2.0;        // p95, counts
  long max_flips = 0;
  long max_missing = 0;
};

struct CheckArgs {
  std::string target;
  std::string session;
  Tolerances tol;
  CommonOptions common;
};

// p-quantile with linear interpolation between order statistics.
double quantile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  if (i + 1 >= v.size()) return v.back();
  return v[i] + (pos - static_cast<double>(i)) * (v[i + 1] - v[i]);
}

std::string session_of(const fs::path& out, const std::string& given) {
  if (!given.empty()) return given;
  const fs::path prov = out / "provenance.json";
  std::ifstream in(prov);
  if (!in) {
    throw UsageError(fmt::format(
        "{}: not found; pass --session SESSION to name the session that {} "
        "was extracted from",
        prov.string(), out.string()));
  }
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw_in_file(prov.string(), fmt::format("not valid JSON: {}", e.what()));
  }
  const auto& options = j["options"];
  if (!options.is_object() || !options.contains("session") ||
      !options["session"].is_string()) {
    throw_at_key(prov.string(), "options.session",
                 "expected the session directory (written by pushlab "
                 "extract); or pass --session");
  }
  return options["session"].get<std::string>();
}

Eigen::Matrix3d rotation_at(const CsvTable& c, size_t row, int rx) {
  return rotation_matrix(Eigen::Vector3d(
      c.number(row, rx), c.number(row, rx + 1), c.number(row, rx + 2)));
}

struct Stat {
  Stat() = default;
  Stat(std::string n, std::string u) : name(std::move(n)), unit(std::move(u)) {}
  std::string name, unit;
  std::vector<double> errors;
  std::vector<double> scores;  // what the tolerance applies to (p95)
  std::optional<double> tolerance;
  std::string rule;
};

int run_check(const CheckArgs& a) {
  const fs::path target(a.target);
  std::string session_dir;
  CsvTable pushes, track;
  bool have_track = false;
  // A session has session.yaml (and its push log is also a pushes.csv); an
  // extract output never has session.yaml.
  if (fs::exists(target / "session.yaml")) {
    session_dir = a.target;
    FeatureOptions options;
    TrackOptions track_options;
    const Extraction e =
        extract_session(session_dir, a.common, options, track_options);
    pushes = parse_csv(push_table_csv(e.features), "(extracted) pushes.csv");
    track = parse_csv(track_table_csv(e.track), "(extracted) track.csv");
    have_track = true;
  } else if (fs::exists(target / "pushes.csv")) {
    session_dir = session_of(target, a.session);
    pushes = read_csv((target / "pushes.csv").string());
    if (fs::exists(target / "track.csv")) {
      track = read_csv((target / "track.csv").string());
      have_track = true;
    }
  } else {
    throw UsageError(fmt::format(
        "{}: expected an extract output directory (with pushes.csv) or a "
        "session directory (with session.yaml)",
        a.target));
  }
  const fs::path truth_dir = fs::path(session_dir) / "truth";
  if (!fs::exists(truth_dir / "pushes.csv")) {
    throw_in_file((truth_dir / "pushes.csv").string(),
                  "not found; only generated sessions (pushlab synth) have "
                  "the truth/ that check compares with");
  }
  const CsvTable truth = read_csv((truth_dir / "pushes.csv").string());

  std::map<long long, size_t> row_of;
  const int id_col = pushes.require_column("push_id");
  for (size_t r = 0; r < pushes.rows.size(); ++r) {
    row_of[pushes.integer(r, id_col)] = r;
  }

  Stat pk[4], vr{"vr (vector)", "deg"}, vr_c[3], delta{"delta_deg", "deg"},
      trans{"trans_mm", "mm"};
  const char* pk_names[4] = {"pk1", "pk2", "pk3", "pk4"};
  const char* vr_names[3] = {"vr_x", "vr_y", "vr_z"};
  for (int k = 0; k < 4; ++k) {
    pk[k] = Stat(pk_names[k], k < 3 ? "counts/s" : "counts");
    if (k < 3) {
      pk[k].tolerance = a.tol.pk_abs;
      pk[k].rule = fmt::format("p95(|err| - {:g}|truth|) <= {:g}", a.tol.pk_rel,
                               a.tol.pk_abs);
    } else {
      pk[k].tolerance = a.tol.pk4;
      pk[k].rule = fmt::format("p95 <= {:g}", a.tol.pk4);
    }
  }
  for (int k = 0; k < 3; ++k) vr_c[k] = Stat(vr_names[k], "deg");
  vr.tolerance = a.tol.vr_deg;
  vr.rule = fmt::format("p95 <= {:g}", a.tol.vr_deg);
  delta.tolerance = a.tol.delta_deg;
  delta.rule = fmt::format("p95 <= {:g}", a.tol.delta_deg);
  trans.tolerance = a.tol.trans_mm;
  trans.rule = fmt::format("p95 <= {:g}", a.tol.trans_mm);

  std::vector<std::string> missing;
  const int truth_id = truth.require_column("push_id");
  for (size_t r = 0; r < truth.rows.size(); ++r) {
    const long long id = truth.integer(r, truth_id);
    auto want = [&](const char* c) {
      return truth.optional_number(r, truth.require_column(c));
    };
    const auto it = row_of.find(id);
    if (it == row_of.end()) {
      missing.push_back(fmt::format("push {}: no row", id));
      continue;
    }
    auto got = [&](const char* c) {
      return pushes.optional_number(it->second, pushes.require_column(c));
    };
    std::vector<std::string> lost;
    for (int k = 0; k < 4; ++k) {
      const auto w = want(pk_names[k]), g = got(pk_names[k]);
      if (!w) continue;
      if (!g) {
        lost.push_back(pk_names[k]);
        continue;
      }
      const double err = std::fabs(*g - *w);
      pk[k].errors.push_back(err);
      pk[k].scores.push_back(k < 3 ? err - a.tol.pk_rel * std::fabs(*w) : err);
    }
    const auto wx = want("vr_x"), gx = got("vr_x");
    if (wx && !gx) lost.push_back("vr");
    if (wx && gx) {
      const Eigen::Vector3d w(*wx, *want("vr_y"), *want("vr_z"));
      const Eigen::Vector3d g(*gx, *got("vr_y"), *got("vr_z"));
      const double e = (g - w).norm() * kDeg;
      vr.errors.push_back(e);
      vr.scores.push_back(e);
      for (int k = 0; k < 3; ++k) {
        vr_c[k].errors.push_back(std::fabs(g[k] - w[k]) * kDeg);
        vr_c[k].scores.push_back(vr_c[k].errors.back());
      }
    }
    for (Stat* s : {&delta, &trans}) {
      const auto w = want(s->name.c_str()), g = got(s->name.c_str());
      if (w && !g) lost.push_back(s->name);
      if (w && g) {
        s->errors.push_back(std::fabs(*g - *w));
        s->scores.push_back(s->errors.back());
      }
    }
    if (!lost.empty()) {
      std::string list;
      for (const auto& l : lost) list += (list.empty() ? "" : " ") + l;
      missing.push_back(fmt::format("push {}: {} empty", id, list));
    }
  }

  // The track: flips and tracked fraction against truth/poses.csv.
  long flips = 0, frames = 0, detected = 0;
  std::vector<double> pose_rot_deg, pose_pos_mm;
  if (have_track && fs::exists(truth_dir / "poses.csv")) {
    const CsvTable poses = read_csv((truth_dir / "poses.csv").string());
    std::vector<double> pt;
    const int pt_col = poses.require_column("t"),
              prx = poses.require_column("rx"),
              ptx = poses.require_column("tx");
    for (size_t r = 0; r < poses.rows.size(); ++r)
      pt.push_back(poses.number(r, pt_col));
    const int t_col = track.require_column("t"),
              d_col = track.require_column("detected"),
              rx = track.require_column("rx"), tx = track.require_column("tx");
    auto truth_row = [&](double t) -> std::optional<size_t> {
      const auto it = std::lower_bound(pt.begin(), pt.end(), t - 1e-6);
      if (it == pt.end() || std::fabs(*it - t) > 1e-6) return std::nullopt;
      return static_cast<size_t>(it - pt.begin());
    };
    std::optional<size_t> prev_row, prev_truth;
    for (size_t r = 0; r < track.rows.size(); ++r) {
      ++frames;
      if (track.integer(r, d_col) == 0) continue;
      ++detected;
      const auto tr = truth_row(track.number(r, t_col));
      if (!tr) continue;
      const Eigen::Matrix3d g = rotation_at(track, r, rx);
      const Eigen::Matrix3d w = rotation_at(poses, *tr, prx);
      pose_rot_deg.push_back(rotation_vector(w.transpose() * g).norm() * kDeg);
      const Eigen::Vector3d gp(track.number(r, tx), track.number(r, tx + 1),
                               track.number(r, tx + 2));
      const Eigen::Vector3d wp(poses.number(*tr, ptx),
                               poses.number(*tr, ptx + 1),
                               poses.number(*tr, ptx + 2));
      pose_pos_mm.push_back((gp - wp).norm() * 1000);
      if (prev_row) {
        const double jump =
            rotation_vector(rotation_at(track, *prev_row, rx).transpose() * g)
                .norm() *
            kDeg;
        const double moved =
            rotation_vector(rotation_at(poses, *prev_truth, prx).transpose() *
                            w)
                .norm() *
            kDeg;
        if (jump > 5.0 && moved < 1.0) ++flips;
      }
      prev_row = r;
      prev_truth = tr;
    }
  }

  // Report.
  fmt::print("check {} against {}\n", a.target, truth_dir.string());
  fmt::print("{:<12} {:<9} {:>4} {:>11} {:>11} {:>11}  {}\n", "feature", "unit",
             "n", "p50", "p95", "max", "tolerance");
  std::vector<std::string> failures;
  auto row = [&](const Stat& s) {
    if (s.errors.empty()) {
      fmt::print("{:<12} {:<9} {:>4} {:>11} {:>11} {:>11}\n", s.name, s.unit, 0,
                 "-", "-", "-");
      return;
    }
    std::string verdict;
    if (s.tolerance) {
      const double score = quantile(s.scores, 0.95);
      const bool ok = score <= *s.tolerance;
      verdict =
          fmt::format("{} ({:.4g}) {}", s.rule, score, ok ? "ok" : "EXCEEDED");
      if (!ok) failures.push_back(s.name);
    }
    fmt::print("{:<12} {:<9} {:>4} {:>11.4g} {:>11.4g} {:>11.4g}  {}\n", s.name,
               s.unit, s.errors.size(), quantile(s.errors, 0.5),
               quantile(s.errors, 0.95),
               *std::max_element(s.errors.begin(), s.errors.end()), verdict);
  };
  for (const Stat& s : pk) row(s);
  row(vr);
  for (const Stat& s : vr_c) row(s);
  row(delta);
  row(trans);
  if (have_track) {
    fmt::print(
        "track        {} frames, {} with the tag: tracked fraction {:.4f}\n",
        frames, detected,
        frames > 0 ? static_cast<double>(detected) / frames : 0.0);
    if (!pose_rot_deg.empty()) {
      fmt::print(
          "pose error   rotation p50 {:.4g} p95 {:.4g} deg, position "
          "p50 {:.4g} p95 {:.4g} mm\n",
          quantile(pose_rot_deg, 0.5), quantile(pose_rot_deg, 0.95),
          quantile(pose_pos_mm, 0.5), quantile(pose_pos_mm, 0.95));
    }
    const bool ok = flips <= a.tol.max_flips;
    fmt::print(
        "flips        {} (jumps > 5 deg where the truth moves < 1 deg; "
        "at most {}) {}\n",
        flips, a.tol.max_flips, ok ? "ok" : "EXCEEDED");
    if (!ok) failures.push_back("flips");
  } else {
    fmt::print("track        no track.csv: flips not checked\n");
  }
  const bool missing_ok =
      static_cast<long>(missing.size()) <= a.tol.max_missing;
  fmt::print("missing      {} of {} pushes (at most {}) {}\n", missing.size(),
             truth.rows.size(), a.tol.max_missing,
             missing_ok ? "ok" : "EXCEEDED");
  for (const std::string& m : missing) fmt::print("             {}\n", m);
  if (!missing_ok) failures.push_back("missing pushes");
  if (failures.empty()) {
    fmt::print("result       PASS\n");
    return 0;
  }
  std::string list;
  for (const auto& f : failures) list += (list.empty() ? "" : ", ") + f;
  fmt::print("result       FAIL: {}\n", list);
  return 1;
}

}  // namespace

std::function<int()> setup_check_command(CLI::App& sub) {
  auto a = std::make_shared<CheckArgs>();
  sub.add_option("target", a->target,
                 "Extract output directory, or a generated session (then "
                 "extracted in memory)")
      ->required();
  sub.add_option("--session", a->session,
                 "The session the output was extracted from (default: from "
                 "its provenance.json)");
  Tolerances& t = a->tol;
  sub.add_option("--tol-delta", t.delta_deg, "delta_deg p95, deg")
      ->capture_default_str();
  sub.add_option("--tol-vr", t.vr_deg, "|V_r - V_r,true| p95, deg")
      ->capture_default_str();
  sub.add_option("--tol-trans", t.trans_mm, "trans_mm p95, mm")
      ->capture_default_str();
  sub.add_option("--tol-pk-rel", t.pk_rel, "pk1..pk3 relative part")
      ->capture_default_str();
  sub.add_option("--tol-pk-abs", t.pk_abs, "pk1..pk3 absolute part, counts/s")
      ->capture_default_str();
  sub.add_option("--tol-pk4", t.pk4, "pk4 p95, counts")->capture_default_str();
  sub.add_option("--max-flips", t.max_flips, "Pose flips allowed")
      ->capture_default_str();
  sub.add_option("--max-missing", t.max_missing, "Missing pushes allowed")
      ->capture_default_str();
  add_common_options(sub, a->common);
  return [a] { return run_check(*a); };
}

}  // namespace pushlab
