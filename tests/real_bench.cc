// Not a test: the rigidity precision of the tracker on visp-rbt-a
// (scripts/bench-real). Prints, per mode, the relative-rotation and
// relative-translation deviations pooled over every pair of tags 2-6; then
// (bundle mode) those of two disjoint tag bundles against each other, the
// layout calibrated from the frames, beside the best single pair's.
#include <fmt/format.h>

#include <cstdio>

#include "real_rigidity.h"
#include "test_support.h"

using namespace pushlab;

namespace {

void print_deviations(const char* name, const test::PairDeviations& d) {
  fmt::print(
      "{:24s} frames {:2d}  rot p50 {:.3f} p95 {:.3f} deg  trans p50 {:.2f} "
      "p95 {:.2f} mm\n",
      name, d.rotation_deg.size(), test::percentile(d.rotation_deg, 0.5),
      test::percentile(d.rotation_deg, 0.95),
      test::percentile(d.translation_mm, 0.5),
      test::percentile(d.translation_mm, 0.95));
}

// Per-frame (refined, not smoothed) relative pose of bundle A against B.
void print_bundles(const std::filesystem::path& dir) {
  TrackOptions options;
  options.smooth = false;
  options.jobs = 1;
  const test::VispBoard board(dir, options);
  const test::SingleTagFigures single =
      test::single_tag_figures(board.singles, {2, 3, 4, 5, 6});
  fmt::print(
      "bundle mode (refined, per frame; layout calibrated from the "
      "frames)\n");
  print_deviations(
      fmt::format("best single pair {}-{}", single.best.a, single.best.b)
          .c_str(),
      single.best);
  struct Split {
    const char* name;
    std::vector<int> a, b;
  };
  const Split splits[] = {
      {"A 0 2 5 / B 1 3 4 6", {0, 2, 5}, {1, 3, 4, 6}},
      {"A 0 2 5 8 10 / B 1 3 4 6 9", {0, 2, 5, 8, 10}, {1, 3, 4, 6, 9}},
      {"A 0 4 8 1 5 9 / B 2 6 10 3", {0, 4, 8, 1, 5, 9}, {2, 6, 10, 3}}};
  for (const Split& split : splits) {
    const Track a = board.track_bundle(dir / "frames", split.a, options);
    const Track b = board.track_bundle(dir / "frames", split.b, options);
    print_deviations(split.name,
                     test::pair_deviations(a.frames, b.frames, 0, 1));
    fmt::print("{:24s} tags dropped as outliers: {}\n", "",
               a.bundle_tags_dropped + b.bundle_tags_dropped);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path dir =
      argc > 1 ? std::filesystem::path(argv[1]) : test::real_data("visp-rbt-a");
  const CameraModel camera = test::visp_camera(dir / "cam.json");
  struct Mode {
    const char* name;
    bool refine, smooth;
  };
  const Mode modes[] = {{"corners", false, false},
                        {"refined", true, false},
                        {"extract", true, true}};
  std::vector<int> ids = {2, 3, 4, 5, 6};
  for (const Mode& mode : modes) {
    TrackOptions options;
    options.refine = mode.refine;
    options.smooth = mode.smooth;
    options.jobs = 1;
    std::map<int, Track> tracks;
    for (int id : ids) {
      const Session s = test::image_session(dir / "frames", camera, 30,
                                            "tag36h11", id, 0.0955);
      tracks[id] = track_video(s, options);
    }
    std::vector<double> rot, tr, z, zt;
    for (size_t i = 0; i < ids.size(); ++i) {
      for (size_t j = i + 1; j < ids.size(); ++j) {
        const test::PairDeviations d = test::pair_deviations(
            tracks[ids[i]].frames, tracks[ids[j]].frames, ids[i], ids[j]);
        rot.insert(rot.end(), d.rotation_deg.begin(), d.rotation_deg.end());
        tr.insert(tr.end(), d.translation_mm.begin(), d.translation_mm.end());
        z.insert(z.end(), d.z.begin(), d.z.end());
        zt.insert(zt.end(), d.z_translation.begin(), d.z_translation.end());
      }
    }
    if (getenv("DUMP")) {
      std::vector<std::vector<double>> m(50, std::vector<double>(10, NAN));
      int col = 0;
      for (size_t i = 0; i < ids.size(); ++i) {
        for (size_t j = i + 1; j < ids.size(); ++j, ++col) {
          const test::PairDeviations d = test::pair_deviations(
              tracks[ids[i]].frames, tracks[ids[j]].frames, ids[i], ids[j]);
          for (size_t k = 0; k < d.frame.size(); ++k)
            m[d.frame[k]][col] = d.rotation_deg[k];
        }
      }
      for (size_t f = 0; f < 50; ++f) {
        fmt::print("{:2d}", f);
        for (double v : m[f]) fmt::print(" {:5.2f}", v);
        fmt::print("\n");
      }
    }
    long detected = 0, frames = 0;
    for (auto& [id, t] : tracks) {
      frames += static_cast<long>(t.frames.size());
      for (auto& f : t.frames) detected += f.detected;
    }
    fmt::print(
        "{:8s} detected {}/{}  rot p50 {:.3f} p95 {:.3f} deg  trans p50 "
        "{:.2f} p95 {:.2f} mm  z sd rot {:.2f} trans {:.2f}\n",
        mode.name, detected, frames, test::percentile(rot, 0.5),
        test::percentile(rot, 0.95), test::percentile(tr, 0.5),
        test::percentile(tr, 0.95), test::sd_of(z), test::sd_of(zt));
  }
  print_bundles(dir);
  return 0;
}
