// Not a test: how well the sd of track.csv and pushes.csv describe the
// errors of the tracker on rendered sessions (docs/methods.md section 1,
// "Uncertainty"). For each session directory given (from `pushlab synth`),
// the z-scores of every clearly visible frame's pose against
// truth/poses.csv and of every push's V_r, rot_deg, delta_deg, trans_mm
// against truth/pushes.csv, for the smoothed track (what extract writes)
// and for the refined frames unsmoothed (the per-frame covariance alone);
// then both split into still frames (by the truth) and moving ones.
//   uncertainty_bench SESSION_DIR...
#include <cstdio>

#include "pushlab/io/csv_reader.h"
#include "pushlab/io/session.h"
#include "pushlab/track/tracker.h"
#include "truth_track.h"
#include "z_scores.h"

namespace pushlab {
namespace {

struct Truth {
  std::vector<Eigen::Matrix3d> rotation;
  std::vector<Eigen::Vector3d> position;
  std::vector<bool> clear;  // in view and not occluded
  std::vector<VisualFeatures> pushes;
};

Truth read_truth(const std::filesystem::path& dir) {
  Truth truth;
  for (const TrackedFrame& f : test::track_from_truth(dir).frames) {
    truth.rotation.push_back(f.rotation);
    truth.position.push_back(f.position_m);
  }
  truth.clear = test::clear_frames(dir);
  const CsvTable t = read_csv((dir / "truth" / "pushes.csv").string());
  const int vr[3] = {t.require_column("vr_x"), t.require_column("vr_y"),
                     t.require_column("vr_z")};
  for (size_t i = 0; i < t.rows.size(); ++i) {
    VisualFeatures v;
    if (t.optional_number(i, vr[0])) {
      v.rotation_vector = Eigen::Vector3d(
          t.number(i, vr[0]), t.number(i, vr[1]), t.number(i, vr[2]));
      v.rot_deg = t.number(i, t.require_column("rot_deg"));
      v.delta_deg = t.number(i, t.require_column("delta_deg"));
      v.trans_mm = t.number(i, t.require_column("trans_mm"));
    }
    truth.pushes.push_back(v);
  }
  return truth;
}

}  // namespace
}  // namespace pushlab

int main(int argc, char** argv) {
  using namespace pushlab;
  if (argc < 2) {
    std::fprintf(stderr, "usage: uncertainty_bench SESSION_DIR...\n");
    return 2;
  }
  test::Calibration smoothed, raw, still[2], moving[2];
  for (int a = 1; a < argc; ++a) {
    const Session session = open_session(argv[a]);
    const Truth truth = read_truth(argv[a]);
    for (bool smooth : {true, false}) {
      TrackOptions options;
      options.jobs = 2;
      options.smooth = smooth;
      const Track track = track_video(session, options);
      test::Calibration& c = smooth ? smoothed : raw;
      test::add_frame_errors(c, track, truth.rotation, truth.position,
                             [&](size_t i) { return truth.clear[i]; });
      // Split by the true motion: still where the object moves less than
      // 0.001 deg and 1 um from the frame before to the frame after.
      auto is_still = [&](size_t i) {
        if (i == 0 || i + 1 >= truth.rotation.size()) return false;
        const double turn =
            Eigen::AngleAxisd(truth.rotation[i - 1].transpose() *
                              truth.rotation[i + 1])
                .angle();
        const double move =
            (truth.position[i + 1] - truth.position[i - 1]).norm();
        return turn < 1e-3 * M_PI / 180 && move < 1e-6;
      };
      test::add_frame_errors(
          still[smooth], track, truth.rotation, truth.position,
          [&](size_t i) { return truth.clear[i] && is_still(i); });
      test::add_frame_errors(
          moving[smooth], track, truth.rotation, truth.position,
          [&](size_t i) { return truth.clear[i] && !is_still(i); });
      test::add_push_errors(c, compute_session_features(session, track),
                            truth.pushes);
    }
  }
  test::print_calibration("smoothed (track.csv, pushes.csv)", smoothed);
  test::print_calibration("refined frames, unsmoothed", raw);
  test::print_calibration("smoothed, still frames", still[1]);
  test::print_calibration("smoothed, moving frames", moving[1]);
  test::print_calibration("unsmoothed, still frames", still[0]);
  test::print_calibration("unsmoothed, moving frames", moving[0]);
  return 0;
}
