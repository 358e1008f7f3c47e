// The tracker on real camera images (issue 18): the precision a rigid board
// of tags shows without ground truth, the honesty of the reported sd, the
// frames kept, and the hand-set turns of the dt-apriltags rotation set.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "pushlab/track/tag_detector.h"
#include "real_rigidity.h"
#include "test_support.h"

namespace pushlab {
namespace {

const std::vector<int>& board_ids() {
  static const std::vector<int> ids{2, 3, 4, 5, 6};
  return ids;
}

TrackOptions per_frame(bool refine) {
  TrackOptions options;
  options.refine = refine;
  options.smooth = false;  // a hand-held camera: every frame on its own
  options.jobs = 1;
  return options;
}

// Every pair of tags 2-6, pooled: the refined track's relative pose
// deviation meets issue 18's targets and beats the corners alone.
TEST(RealImages, BoardRigidityMeetsThePrecisionTargets) {
  const auto dir = test::real_data("visp-rbt-a");
  const test::RigidityStats corners = test::board_rigidity(
      test::track_board(dir, board_ids(), per_frame(false)), board_ids());
  const test::RigidityStats refined = test::board_rigidity(
      test::track_board(dir, board_ids(), per_frame(true)), board_ids());
  std::printf("corners: rot p50 %.3f p95 %.3f deg, mm p95 %.2f, z sd %.2f\n",
              corners.rotation_p50_deg, corners.rotation_p95_deg,
              corners.translation_p95_mm, corners.z_rotation_sd);
  std::printf("refined: rot p50 %.3f p95 %.3f deg, mm p95 %.2f, z sd %.3f\n",
              refined.rotation_p50_deg, refined.rotation_p95_deg,
              refined.translation_p95_mm, refined.z_rotation_sd);
  EXPECT_LE(refined.rotation_p50_deg, 0.35);
  EXPECT_LE(refined.rotation_p95_deg, 1.5);
  EXPECT_LE(refined.translation_p95_mm, 8.0);
  EXPECT_LT(refined.rotation_p50_deg, 0.8 * corners.rotation_p50_deg);
  EXPECT_LT(refined.rotation_p95_deg, 0.8 * corners.rotation_p95_deg);
  // The sd the track reports says what the deviations are.
  EXPECT_GE(refined.z_rotation_sd, 0.8);
  EXPECT_LE(refined.z_rotation_sd, 1.25);
  EXPECT_GE(refined.z_translation_sd, 0.8);
  EXPECT_LE(refined.z_translation_sd, 1.25);
}

// The hand-held camera's rolling shutter shears the moving tags: the
// deviations grew with the camera's speed (still frames: position z-score
// sd 0.95, frames moving 7-20 mm/frame: 1.99). Moving each pose to the
// principal row's time takes the p95 down by a third or more (1.15 to 0.67
// deg, 6.2 to 3.3 mm).
TEST(RealImages, RollingShutterCorrectionReducesTheDeviations) {
  const auto dir = test::real_data("visp-rbt-a");
  const test::RigidityStats corrected = test::board_rigidity(
      test::track_board(dir, board_ids(), per_frame(true)), board_ids());
  const test::RigidityStats global = test::board_rigidity(
      test::track_board(dir, board_ids(), per_frame(true), true), board_ids());
  std::printf(
      "global shutter assumed: rot p95 %.3f deg, mm p95 %.2f, z sd "
      "%.2f / %.2f\n",
      global.rotation_p95_deg, global.translation_p95_mm, global.z_rotation_sd,
      global.z_translation_sd);
  EXPECT_LT(corrected.rotation_p95_deg, 0.75 * global.rotation_p95_deg);
  EXPECT_LT(corrected.translation_p95_mm, 0.75 * global.translation_p95_mm);
  EXPECT_LT(corrected.z_translation_sd, global.z_translation_sd - 0.2);
}

// extract's own track (smoothed, at 30 fps): the smoothing cannot average a
// hand-held camera's frames, so they are refined on the full pixel budget
// (pixel_budget.h) and meet the same targets; on the smaller budget of 30
// fps they did not (p50 0.363 deg).
TEST(RealImages, ExtractsTrackMeetsThePrecisionTargets) {
  const auto dir = test::real_data("visp-rbt-a");
  TrackOptions options;
  options.jobs = 1;
  const test::RigidityStats extract = test::board_rigidity(
      test::track_board(dir, board_ids(), options), board_ids());
  std::printf("extract: rot p50 %.3f p95 %.3f deg, mm p95 %.2f, z sd %.3f\n",
              extract.rotation_p50_deg, extract.rotation_p95_deg,
              extract.translation_p95_mm, extract.z_rotation_sd);
  EXPECT_LE(extract.rotation_p50_deg, 0.35);
  EXPECT_LE(extract.rotation_p95_deg, 1.5);
  EXPECT_LE(extract.translation_p95_mm, 8.0);
  // The smoothed track's sd say what its deviations are too.
  EXPECT_GE(extract.z_rotation_sd, 0.8);
  EXPECT_LE(extract.z_rotation_sd, 1.25);
  EXPECT_GE(extract.z_translation_sd, 0.8);
  EXPECT_LE(extract.z_translation_sd, 1.25);
}

// Every frame where libapriltag alone (full frame) finds a tag of the board
// is a tracked frame, refined or not.
TEST(RealImages, TrackerKeepsEveryFrameLibapriltagDetects) {
  const auto dir = test::real_data("visp-rbt-a");
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir / "frames")) {
    files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  TagDetector detector("tag36h11");
  std::map<int, std::vector<size_t>> seen;
  for (size_t i = 0; i < files.size(); ++i) {
    const cv::Mat1b image = cv::imread(files[i], cv::IMREAD_GRAYSCALE);
    for (const TagDetection& d : detector.detect(image))
      seen[d.id].push_back(i);
  }
  ASSERT_GE(seen.size(), 8u);
  for (bool refine : {false, true}) {
    std::vector<int> ids;
    for (const auto& [id, frames] : seen) ids.push_back(id);
    const test::BoardTracks tracks =
        test::track_board(dir, ids, per_frame(refine));
    for (const auto& [id, frames] : seen) {
      const Track& track = tracks.at(id);
      ASSERT_EQ(track.frames.size(), files.size());
      for (size_t i : frames) {
        EXPECT_TRUE(track.frames[i].detected)
            << "tag " << id << " frame " << i << " refine " << refine;
      }
      EXPECT_EQ(track.rejected, 0) << "tag " << id;
    }
  }
}

// The turns between neighbouring poses of the rotation set are 10 deg as set
// by hand (to ~1 deg away from facing the camera, where the tilt of a 70 px
// tag is barely seen): the refined poses come nearer than the corners'.
TEST(RealImages, RotationSetTurnsAreTenDegrees) {
  const auto dir = test::real_data("dt-apriltags-rotation");
  const auto scratch = test::fresh_dir("rotation-set");
  test::TurnErrors e[2];
  double p50[2];
  for (int refine = 0; refine < 2; ++refine) {
    const auto poses =
        test::track_rotation_set(dir, scratch, per_frame(refine == 1));
    for (const auto& p : poses) EXPECT_TRUE(p.detected) << p.nominal_deg;
    e[refine] = test::rotation_set_turn_errors(poses);
    ASSERT_EQ(e[refine].error_deg.size(), 14u);
    std::vector<double> abs_error;
    for (double x : e[refine].error_deg) abs_error.push_back(std::abs(x));
    p50[refine] = test::percentile(abs_error, 0.5);
    for (size_t k = 0; k < abs_error.size(); ++k) {
      EXPECT_LT(abs_error[k], 6.0) << "turn " << k << " refine " << refine;
    }
  }
  std::printf("|turn - 10 deg| p50: corners %.3f, refined %.3f\n", p50[0],
              p50[1]);
  EXPECT_LT(p50[1], 1.0);
  EXPECT_LT(p50[1], p50[0]);
}

}  // namespace
}  // namespace pushlab
