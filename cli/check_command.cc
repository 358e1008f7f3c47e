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
#include <optional>
#include <string>
#include <vector>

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
double quantile(std::vector<double> values, double probability) {
  std::sort(values.begin(), values.end());
  const double pos = probability * static_cast<double>(values.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  if (i + 1 >= values.size()) return values.back();
  return values[i] +
         (pos - static_cast<double>(i)) * (values[i + 1] - values[i]);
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

Eigen::Matrix3d rotation_at(const CsvTable& table, size_t row, int rx) {
  return rotation_matrix(Eigen::Vector3d(table.number(row, rx),
                                         table.number(row, rx + 1),
                                         table.number(row, rx + 2)));
}

struct Stat {
  Stat() = default;
  Stat(std::string stat_name, std::string stat_unit)
      : name(std::move(stat_name)), unit(std::move(stat_unit)) {}
  std::string name, unit;
  std::vector<double> errors;
  std::vector<double> scores;  // what the tolerance applies to (p95)
  std::optional<double> tolerance;
  std::string rule;
};

// What check compares: the extracted tables and the session's truth.
struct CheckInputs {
  std::string session_dir;
  CsvTable pushes, track;
  bool have_track = false;
  fs::path truth_dir;
  CsvTable truth;
};

CheckInputs read_inputs(const CheckArgs& args) {
  const fs::path target(args.target);
  CheckInputs in;
  // A session has session.yaml (and its push log is also a pushes.csv); an
  // extract output never has session.yaml.
  if (fs::exists(target / "session.yaml")) {
    in.session_dir = args.target;
    FeatureOptions options;
    TrackOptions track_options;
    const Extraction e =
        extract_session(in.session_dir, args.common, options, track_options);
    in.pushes = parse_csv(push_table_csv(e.features), "(extracted) pushes.csv");
    in.track = parse_csv(track_table_csv(e.track), "(extracted) track.csv");
    in.have_track = true;
  } else if (fs::exists(target / "pushes.csv")) {
    in.session_dir = session_of(target, args.session);
    in.pushes = read_csv((target / "pushes.csv").string());
    if (fs::exists(target / "track.csv")) {
      in.track = read_csv((target / "track.csv").string());
      in.have_track = true;
    }
  } else {
    throw UsageError(fmt::format(
        "{}: expected an extract output directory (with pushes.csv) or a "
        "session directory (with session.yaml)",
        args.target));
  }
  in.truth_dir = fs::path(in.session_dir) / "truth";
  if (!fs::exists(in.truth_dir / "pushes.csv")) {
    throw_in_file((in.truth_dir / "pushes.csv").string(),
                  "not found; only generated sessions (pushlab synth) have "
                  "the truth/ that check compares with");
  }
  in.truth = read_csv((in.truth_dir / "pushes.csv").string());
  return in;
}

const char* const kPkNames[4] = {"pk1", "pk2", "pk3", "pk4"};
const char* const kVrNames[3] = {"vr_x", "vr_y", "vr_z"};

// The errors of the push features, each with its tolerance rule.
struct PushStats {
  Stat pk[4], vr{"vr (vector)", "deg"}, vr_c[3], delta{"delta_deg", "deg"},
      trans{"trans_mm", "mm"};
};

PushStats push_stats(const Tolerances& tol) {
  PushStats stats;
  for (int k = 0; k < 4; ++k) {
    Stat& pk = stats.pk[k];
    pk = Stat(kPkNames[k], k < 3 ? "counts/s" : "counts");
    if (k < 3) {
      pk.tolerance = tol.pk_abs;
      pk.rule = fmt::format("p95(|err| - {:g}|truth|) <= {:g}", tol.pk_rel,
                            tol.pk_abs);
    } else {
      pk.tolerance = tol.pk4;
      pk.rule = fmt::format("p95 <= {:g}", tol.pk4);
    }
  }
  for (int k = 0; k < 3; ++k) stats.vr_c[k] = Stat(kVrNames[k], "deg");
  stats.vr.tolerance = tol.vr_deg;
  stats.vr.rule = fmt::format("p95 <= {:g}", tol.vr_deg);
  stats.delta.tolerance = tol.delta_deg;
  stats.delta.rule = fmt::format("p95 <= {:g}", tol.delta_deg);
  stats.trans.tolerance = tol.trans_mm;
  stats.trans.rule = fmt::format("p95 <= {:g}", tol.trans_mm);
  return stats;
}

// Each truth push against its extracted row: the errors into `stats`, the
// pushes without a row or with features empty into `missing`.
void compare_pushes(const CsvTable& pushes, const CsvTable& truth,
                    const Tolerances& tol, PushStats& stats,
                    std::vector<std::string>& missing) {
  std::map<long long, size_t> row_of;
  const int id_col = pushes.require_column("push_id");
  for (size_t r = 0; r < pushes.rows.size(); ++r) {
    row_of[pushes.integer(r, id_col)] = r;
  }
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
      const auto w = want(kPkNames[k]), g = got(kPkNames[k]);
      if (!w) continue;
      if (!g) {
        lost.push_back(kPkNames[k]);
        continue;
      }
      const double err = std::fabs(*g - *w);
      stats.pk[k].errors.push_back(err);
      stats.pk[k].scores.push_back(k < 3 ? err - tol.pk_rel * std::fabs(*w)
                                         : err);
    }
    const auto wx = want("vr_x"), gx = got("vr_x");
    if (wx && !gx) lost.push_back("vr");
    if (wx && gx) {
      const Eigen::Vector3d w(*wx, *want("vr_y"), *want("vr_z"));
      const Eigen::Vector3d g(*gx, *got("vr_y"), *got("vr_z"));
      const double e = (g - w).norm() * kDeg;
      stats.vr.errors.push_back(e);
      stats.vr.scores.push_back(e);
      for (int k = 0; k < 3; ++k) {
        stats.vr_c[k].errors.push_back(std::fabs(g[k] - w[k]) * kDeg);
        stats.vr_c[k].scores.push_back(stats.vr_c[k].errors.back());
      }
    }
    for (Stat* s : {&stats.delta, &stats.trans}) {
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
}

// The track against truth/poses.csv: flips, tracked fraction, pose errors.
struct TrackStats {
  long flips = 0, frames = 0, detected = 0;
  std::vector<double> pose_rot_deg, pose_pos_mm;
};

TrackStats compare_track(const CsvTable& track, const CsvTable& poses) {
  TrackStats stats;
  std::vector<double> pt;
  const int pt_col = poses.require_column("t"),
            prx = poses.require_column("rx"), ptx = poses.require_column("tx");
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
    ++stats.frames;
    if (track.integer(r, d_col) == 0) continue;
    ++stats.detected;
    const auto tr = truth_row(track.number(r, t_col));
    if (!tr) continue;
    const Eigen::Matrix3d g = rotation_at(track, r, rx);
    const Eigen::Matrix3d w = rotation_at(poses, *tr, prx);
    stats.pose_rot_deg.push_back(rotation_vector(w.transpose() * g).norm() *
                                 kDeg);
    const Eigen::Vector3d gp(track.number(r, tx), track.number(r, tx + 1),
                             track.number(r, tx + 2));
    const Eigen::Vector3d wp(poses.number(*tr, ptx), poses.number(*tr, ptx + 1),
                             poses.number(*tr, ptx + 2));
    stats.pose_pos_mm.push_back((gp - wp).norm() * 1000);
    if (prev_row) {
      const double jump =
          rotation_vector(rotation_at(track, *prev_row, rx).transpose() * g)
              .norm() *
          kDeg;
      const double moved =
          rotation_vector(rotation_at(poses, *prev_truth, prx).transpose() * w)
              .norm() *
          kDeg;
      if (jump > 5.0 && moved < 1.0) ++stats.flips;
    }
    prev_row = r;
    prev_truth = tr;
  }
  return stats;
}

// One line of the table; a tolerance exceeded names the feature in
// `failures`.
void print_stat(const Stat& stat, std::vector<std::string>& failures) {
  if (stat.errors.empty()) {
    fmt::print("{:<12} {:<9} {:>4} {:>11} {:>11} {:>11}\n", stat.name,
               stat.unit, 0, "-", "-", "-");
    return;
  }
  std::string verdict;
  if (stat.tolerance) {
    const double score = quantile(stat.scores, 0.95);
    const bool ok = score <= *stat.tolerance;
    verdict =
        fmt::format("{} ({:.4g}) {}", stat.rule, score, ok ? "ok" : "EXCEEDED");
    if (!ok) failures.push_back(stat.name);
  }
  fmt::print("{:<12} {:<9} {:>4} {:>11.4g} {:>11.4g} {:>11.4g}  {}\n",
             stat.name, stat.unit, stat.errors.size(),
             quantile(stat.errors, 0.5), quantile(stat.errors, 0.95),
             *std::max_element(stat.errors.begin(), stat.errors.end()),
             verdict);
}

void print_track(const TrackStats& stats, long max_flips,
                 std::vector<std::string>& failures) {
  fmt::print(
      "track        {} frames, {} with the tag: tracked fraction {:.4f}\n",
      stats.frames, stats.detected,
      stats.frames > 0 ? static_cast<double>(stats.detected) / stats.frames
                       : 0.0);
  if (!stats.pose_rot_deg.empty()) {
    fmt::print(
        "pose error   rotation p50 {:.4g} p95 {:.4g} deg, position "
        "p50 {:.4g} p95 {:.4g} mm\n",
        quantile(stats.pose_rot_deg, 0.5), quantile(stats.pose_rot_deg, 0.95),
        quantile(stats.pose_pos_mm, 0.5), quantile(stats.pose_pos_mm, 0.95));
  }
  const bool ok = stats.flips <= max_flips;
  fmt::print(
      "flips        {} (jumps > 5 deg where the truth moves < 1 deg; "
      "at most {}) {}\n",
      stats.flips, max_flips, ok ? "ok" : "EXCEEDED");
  if (!ok) failures.push_back("flips");
}

int run_check(const CheckArgs& args) {
  const CheckInputs in = read_inputs(args);
  PushStats stats = push_stats(args.tol);
  std::vector<std::string> missing;
  compare_pushes(in.pushes, in.truth, args.tol, stats, missing);
  std::optional<TrackStats> track;
  if (in.have_track && fs::exists(in.truth_dir / "poses.csv")) {
    track = compare_track(in.track,
                          read_csv((in.truth_dir / "poses.csv").string()));
  }

  fmt::print("check {} against {}\n", args.target, in.truth_dir.string());
  fmt::print("{:<12} {:<9} {:>4} {:>11} {:>11} {:>11}  {}\n", "feature", "unit",
             "n", "p50", "p95", "max", "tolerance");
  std::vector<std::string> failures;
  for (const Stat& s : stats.pk) print_stat(s, failures);
  print_stat(stats.vr, failures);
  for (const Stat& s : stats.vr_c) print_stat(s, failures);
  print_stat(stats.delta, failures);
  print_stat(stats.trans, failures);
  if (in.have_track) {
    // A track without truth poses: no frames compared, none flipped.
    print_track(track ? *track : TrackStats{}, args.tol.max_flips, failures);
  } else {
    fmt::print("track        no track.csv: flips not checked\n");
  }
  const bool missing_ok =
      static_cast<long>(missing.size()) <= args.tol.max_missing;
  fmt::print("missing      {} of {} pushes (at most {}) {}\n", missing.size(),
             in.truth.rows.size(), args.tol.max_missing,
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
  auto args = std::make_shared<CheckArgs>();
  sub.add_option("target", args->target,
                 "Extract output directory, or a generated session (then "
                 "extracted in memory)")
      ->required();
  sub.add_option("--session", args->session,
                 "The session the output was extracted from (default: from "
                 "its provenance.json)");
  Tolerances& tol = args->tol;
  sub.add_option("--tol-delta", tol.delta_deg, "delta_deg p95, deg")
      ->capture_default_str();
  sub.add_option("--tol-vr", tol.vr_deg, "|V_r - V_r,true| p95, deg")
      ->capture_default_str();
  sub.add_option("--tol-trans", tol.trans_mm, "trans_mm p95, mm")
      ->capture_default_str();
  sub.add_option("--tol-pk-rel", tol.pk_rel, "pk1..pk3 relative part")
      ->capture_default_str();
  sub.add_option("--tol-pk-abs", tol.pk_abs, "pk1..pk3 absolute part, counts/s")
      ->capture_default_str();
  sub.add_option("--tol-pk4", tol.pk4, "pk4 p95, counts")
      ->capture_default_str();
  sub.add_option("--max-flips", tol.max_flips, "Pose flips allowed")
      ->capture_default_str();
  sub.add_option("--max-missing", tol.max_missing, "Missing pushes allowed")
      ->capture_default_str();
  add_common_options(sub, args->common);
  return [args] { return run_check(*args); };
}

}  // namespace pushlab
