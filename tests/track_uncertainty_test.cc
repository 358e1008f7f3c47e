// The sd the tracker writes to track.csv against the truth of a rendered 30
// fps session (docs/methods.md sections 1 and 9): the z-scores of every
// clearly visible frame, smoothed, have an sd near 1 per rotation and
// position axis. At 30 fps the refinement works on the smaller pixel
// budget (~980 pixels), where scaling the covariance by the model-error
// factor alone overstated the sd (position z-score sd 0.75-0.79 on
// scripts/bench-uncertainty's sessions).
#include <gtest/gtest.h>

#include "pushlab/io/csv_reader.h"
#include "pushlab/io/session.h"
#include "pushlab/track/tracker.h"
#include "test_support.h"
#include "truth_track.h"
#include "z_scores.h"

namespace pushlab {
namespace {

// Three short sessions pooled: one session's errors share much (its
// z-scores' mean is 0.2-0.4 sd from 0 per axis), so one alone says little,
// and three scatter about the 13 sessions of scripts/bench-uncertainty
// (0.83-0.93 smoothed) by a few hundredths: the lower bound is 0.75 here.
// Before, they had 0.72-1.00 (position x and z 0.72, 0.73).
TEST(TrackUncertainty, SmoothedSdIsCalibratedAgainstTruthAt30Fps) {
  const char* cases[][2] = {
      {"track-uncertainty-30fps-a",
       "multi-direction --pushes 4 --duration-scale 0.5 --fps 30 --seed 25"},
      {"track-uncertainty-30fps-b",
       "multi-direction --pushes 4 --duration-scale 0.5 --fps 30 --seed 26 "
       "--manipulation pitch"},
      {"track-uncertainty-30fps-c",
       "multi-distance --pushes 4 --duration-scale 0.5 --fps 30 --seed 27"}};
  test::Calibration c;
  for (const auto& [name, args] : cases) {
    const auto dir = test::generated_session(name, args);
    const Session session = open_session(dir.string());
    std::vector<Eigen::Matrix3d> rotation;
    std::vector<Eigen::Vector3d> position;
    for (const TrackedFrame& f : test::track_from_truth(dir).frames) {
      rotation.push_back(f.rotation);
      position.push_back(f.position_m);
    }
    const std::vector<bool> clear = test::clear_frames(dir);
    TrackOptions options;
    options.jobs = 2;
    const Track track = track_video(session, options);
    test::add_frame_errors(c, track, rotation, position, [&](size_t i) {
      return i < clear.size() && clear[i];
    });
  }
  test::print_calibration("smoothed track, 30 fps", c);
  for (int k = 0; k < 3; ++k) {
    EXPECT_GE(c.rotation[k].z.size(), 1500u);
    EXPECT_GE(c.rotation[k].sd(), 0.75) << "rotation axis " << k;
    EXPECT_LE(c.rotation[k].sd(), 1.25) << "rotation axis " << k;
    EXPECT_GE(c.position[k].sd(), 0.75) << "position axis " << k;
    EXPECT_LE(c.position[k].sd(), 1.25) << "position axis " << k;
  }
}

}  // namespace
}  // namespace pushlab
