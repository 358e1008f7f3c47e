// Not a test: the tracker's precision on real images (scripts/bench-real).
// visp-rbt-a: the relative pose of every pair of tags 2-6 of one rigid
// board over the frames (rigidity), pooled; per pair with --pairs, by the
// camera's speed with --speed. The dt-apriltags rotation set: each
// neighbour pair's turn against the nominal 10 deg. Modes: corners alone
// (libapriltag + IPPE), the refined per-frame track, and extract's track
// (smoothed, with extract's pixel budget), each with the rolling-shutter
// correction (line delay 1 / (30 fps x 480 rows), real_rigidity.h) and
// without it (-gs, a global shutter assumed). Tag
// bundles: two disjoint bundles of the board against each other (the layout
// calibrated from the frames), beside the best single pair.
#include <fmt/format.h>

#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>

#include "real_rigidity.h"
#include "test_support.h"

namespace pushlab {
namespace {

struct Mode {
  const char* name;
  bool refine, smooth;
  bool global_shutter = false;  // no rolling-shutter correction
};

constexpr Mode kModes[] = {{"corners", false, false},
                           {"refined", true, false},
                           {"extract", true, true},
                           {"refined-gs", true, false, true},
                           {"extract-gs", true, true, true}};

TrackOptions mode_options(const Mode& mode) {
  TrackOptions options;
  options.refine = mode.refine;
  options.smooth = mode.smooth;
  options.jobs = 1;
  return options;
}

void print_board(const std::filesystem::path& dir, const std::vector<int>& ids,
                 bool pairs, bool speed) {
  fmt::print(
      "visp-rbt-a, tags {}: relative pose deviation over the frames, every "
      "pair pooled\n",
      fmt::join(ids, " "));
  fmt::print("{:10s} {:>9s} {:>8s} {:>8s} {:>8s} {:>8s} {:>7s} {:>7s}\n",
             "mode", "detected", "rot p50", "rot p95", "mm p50", "mm p95",
             "z rot", "z mm");
  for (const Mode& mode : kModes) {
    const test::BoardTracks board =
        test::track_board(dir, ids, mode_options(mode), mode.global_shutter);
    const test::RigidityStats s = test::board_rigidity(board, ids);
    fmt::print(
        "{:10s} {:>4}/{:<4} {:8.3f} {:8.3f} {:8.2f} {:8.2f} {:7.2f} {:7.2f}\n",
        mode.name, s.detected, s.frames, s.rotation_p50_deg, s.rotation_p95_deg,
        s.translation_p50_mm, s.translation_p95_mm, s.z_rotation_sd,
        s.z_translation_sd);
    if (speed) {
      // The board's speed at each frame: the first tag's centre, mm per
      // frame (central difference).
      const auto& f0 = board.at(ids[0]).frames;
      auto mm_per_frame = [&](long k) -> double {
        if (k < 1 || k + 1 >= static_cast<long>(f0.size()) ||
            !f0[k - 1].detected || !f0[k + 1].detected) {
          return NAN;
        }
        return 500 * (f0[k + 1].position_m - f0[k - 1].position_m).norm();
      };
      const double edges[] = {0, 3, 10, 1e9};
      for (int b = 0; b < 3; ++b) {
        std::vector<double> zr, zt;
        for (const test::PairDeviations& d : s.pairs) {
          for (size_t k = 0; k < d.frame.size(); ++k) {
            const double v = mm_per_frame(d.frame[k]);
            if (!(v >= edges[b] && v < edges[b + 1])) continue;
            for (int a = 0; a < 3; ++a) zr.push_back(d.z[3 * k + a]);
            if (d.z_translation.size() == d.z.size()) {
              for (int a = 0; a < 3; ++a)
                zt.push_back(d.z_translation[3 * k + a]);
            }
          }
        }
        fmt::print(
            "    speed {:g}-{:g} mm/frame: {} values, z sd rot {:.2f} mm "
            "{:.2f}\n",
            edges[b], edges[b + 1], zr.size(), test::sd_of(zr),
            test::sd_of(zt));
      }
    }
    if (!pairs) continue;
    for (const test::PairDeviations& d : s.pairs) {
      fmt::print(
          "    {}-{}: {} frames, rot p50 {:.3f} p95 {:.3f} deg, "
          "mm p95 {:.2f}\n",
          d.a, d.b, d.rotation_deg.size(),
          test::percentile(d.rotation_deg, 0.5),
          test::percentile(d.rotation_deg, 0.95),
          test::percentile(d.translation_mm, 0.95));
    }
  }
}

void print_deviations(const std::string& name, const test::PairDeviations& d) {
  fmt::print(
      "{:28s} {:2d} frames  rot p50 {:.3f} p95 {:.3f} deg  mm p50 {:.2f} "
      "p95 {:.2f}  z sd rot {:.2f} mm {:.2f}\n",
      name, d.rotation_deg.size(), test::percentile(d.rotation_deg, 0.5),
      test::percentile(d.rotation_deg, 0.95),
      test::percentile(d.translation_mm, 0.5),
      test::percentile(d.translation_mm, 0.95), test::sd_of(d.z),
      test::sd_of(d.z_translation));
}

// Per-frame (refined, not smoothed) relative pose of bundle A against B.
void print_bundles(const std::filesystem::path& dir) {
  const test::VispBoard board(dir, mode_options(kModes[1]));
  fmt::print(
      "\nvisp-rbt-a, tag bundles (refined, per frame; layout calibrated from "
      "the frames): A against B\n");
  const test::PairDeviations best =
      test::best_pair(test::board_rigidity(board.singles, {2, 3, 4, 5, 6}));
  print_deviations(fmt::format("best single pair {}-{}", best.a, best.b), best);
  struct Split {
    const char* name;
    std::vector<int> a, b;
  };
  const Split splits[] = {
      {"A 0 2 4 6 / B 1 3 5", {0, 2, 4, 6}, {1, 3, 5}},
      {"A 0 2 5 / B 1 3 4 6", {0, 2, 5}, {1, 3, 4, 6}},
      {"A 0 1 4 5 / B 2 3 6", {0, 1, 4, 5}, {2, 3, 6}},
      {"A 0 3 5 / B 1 2 4 6", {0, 3, 5}, {1, 2, 4, 6}},
      {"A 0 2 5 / B 1 3 6", {0, 2, 5}, {1, 3, 6}},
      {"A 0 2 / B 1 3", {0, 2}, {1, 3}},
      {"A 0 2 5 8 10 / B 1 3 4 6 9", {0, 2, 5, 8, 10}, {1, 3, 4, 6, 9}},
      {"A 0 1 4 5 8 9 / B 2 3 6 10", {0, 1, 4, 5, 8, 9}, {2, 3, 6, 10}}};
  for (const Split& split : splits) {
    const Track a =
        board.track_bundle(dir / "frames", split.a, mode_options(kModes[1]));
    const Track b =
        board.track_bundle(dir / "frames", split.b, mode_options(kModes[1]));
    print_deviations(split.name,
                     test::pair_deviations(a.frames, b.frames, 0, 1));
    fmt::print("{:28s} tags dropped as outliers: {}\n", "",
               a.bundle_tags_dropped + b.bundle_tags_dropped);
    // The single tags not in B against B: the board pose from one tag,
    // judged by the same reference as A's. The best by rotation p50.
    test::PairDeviations best_single;
    double best_p50 = INFINITY;
    for (int id = 0; id <= 6; ++id) {
      if (std::count(split.b.begin(), split.b.end(), id) != 0) continue;
      test::PairDeviations t =
          test::pair_deviations(board.singles.at(id).frames, b.frames, id, 1);
      const double p50 = test::percentile(t.rotation_deg, 0.5);
      if (p50 < best_p50) best_p50 = p50, best_single = std::move(t);
    }
    print_deviations(fmt::format("  best single tag {} vs B", best_single.a),
                     best_single);
  }
}

void print_rotation_set(const std::filesystem::path& dir) {
  const std::filesystem::path scratch =
      std::filesystem::temp_directory_path() / "pushlab-bench-real";
  fmt::print(
      "\ndt-apriltags rotation set: neighbour turns against the nominal 10 "
      "deg (set by hand)\n");
  for (const Mode& mode : kModes) {
    // One image per pose: nothing to smooth, no motion to shear it.
    if (mode.smooth || mode.global_shutter) continue;
    const auto poses =
        test::track_rotation_set(dir, scratch, mode_options(mode));
    const test::TurnErrors e = test::rotation_set_turn_errors(poses);
    std::vector<double> abs_error;
    for (double x : e.error_deg) abs_error.push_back(std::abs(x));
    fmt::print(
        "{:8s} {} turns: |turn - 10| p50 {:.3f} max {:.3f} deg, z sd {:.2f}; "
        "errors {:.2f}\n",
        mode.name, e.error_deg.size(), test::percentile(abs_error, 0.5),
        test::percentile(abs_error, 1.0), test::sd_of(e.z),
        fmt::join(e.error_deg, " "));
  }
  std::filesystem::remove_all(scratch);
}

}  // namespace
}  // namespace pushlab

int main(int argc, char** argv) {
  using namespace pushlab;
  bool pairs = false, speed = false;
  std::vector<int> ids = {2, 3, 4, 5, 6};
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--pairs") == 0) {
      pairs = true;
    } else if (std::strcmp(argv[i], "--speed") == 0) {
      speed = true;
    } else if (std::strcmp(argv[i], "--ids") == 0 && i + 1 < argc) {
      ids.clear();
      std::stringstream list(argv[++i]);
      for (std::string id; std::getline(list, id, ',');) {
        if (!id.empty()) ids.push_back(std::atoi(id.c_str()));
      }
      if (ids.size() < 2) {
        fmt::print(stderr, "real_bench: --ids needs two or more tag ids\n");
        return 2;
      }
    } else {
      fmt::print(stderr,
                 "usage: real_bench [--pairs] [--speed] [--ids 2,3,4,5,6]\n");
      return 2;
    }
  }
  print_board(test::real_data("visp-rbt-a"), ids, pairs, speed);
  print_bundles(test::real_data("visp-rbt-a"));
  print_rotation_set(test::real_data("dt-apriltags-rotation"));
  return 0;
}
