// Not a test: how much a refined pose depends on where its refinement
// starts, for scripts/bench-start (issue 21): every frame of a generated
// session is refined from its own detection's corner pose, as extract does, and
// from the previous frame's refined pose, as a tracker that skipped libapriltag
// on a continuous track would; the two are compared with each other, and
// each with the session's truth. With --polish both are refined once more
// from where they ended, which shows how much of the difference a second
// refinement (twice the cost) removes. Last, both tracks are smoothed as
// extract smooths its track (the smoothed poses are track.csv's), and
// compared again.
#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <vector>

#include "percentile.h"
#include "pushlab/io/session.h"
#include "pushlab/io/video_source.h"
#include "pushlab/track/photometric_refinement.h"
#include "pushlab/track/tag_detector.h"
#include "pushlab/track/tag_family.h"
#include "pushlab/track/tag_pose.h"
#include "pushlab/track/temporal_smoothing.h"
#include "pushlab/track/track.h"
#include "pushlab/track/tracker.h"
#include "truth_track.h"

namespace pushlab {
namespace {

void report(const char* name, const std::vector<double>& v, double unit,
            const char* unit_name) {
  fmt::print("  {:<34} n {:5}  p50 {:.4f}  p95 {:.4f}  max {:.4f} {}\n", name,
             v.size(), test::percentile(v, 0.5) * unit,
             test::percentile(v, 0.95) * unit, test::percentile(v, 1.0) * unit,
             unit_name);
}

// pixels: the refinement's budget; 0 for extract's at the session's frame
// rate (refinement_pixels).
int run(const std::string& dir, int pixels, bool polish) {
  SessionOpenOptions open;
  open.scan_video = false;
  const Session session = open_session(dir, open);
  const SessionManifest& m = session.manifest;
  if (pixels == 0) pixels = refinement_pixels(TrackOptions(), m.video.fps);
  TagDetector detector(m.tag.family);
  PhotometricOptions options;
  options.max_pixels = pixels;
  const PhotometricRefiner refiner(
      session.camera, make_tag_template(detector.family(), m.tag.id),
      m.tag.size_m, options);
  const std::vector<TrackedFrame> truth = test::track_from_truth(dir).frames;
  auto refine = [&](const cv::Mat1b& image, const TagPose& start) {
    PhotometricResult r = refiner.refine(image, start);
    if (polish && r.ok) r = refiner.refine(image, r.pose);
    return r;
  };

  // Both tracks, frame by frame, for the smoothing; a frame without a
  // warm-started refinement keeps the detection-started one in both.
  std::vector<TrackedFrame> own_track, warm_track;
  auto tracked = [](const Frame& f, const PhotometricResult& r) {
    TrackedFrame t;
    t.frame = f.index;
    t.t = f.t;
    t.detected = true;
    t.rotation = r.pose.rotation;
    t.position_m = r.pose.translation;
    const Eigen::Matrix<double, 6, 1> variance = r.pose_covariance.diagonal();
    t.rotation_sd_rad = variance.head<3>().cwiseMax(0).cwiseSqrt();
    t.position_sd_m = variance.tail<3>().cwiseMax(0).cwiseSqrt();
    return t;
  };
  VideoSource source(dir, m);
  Frame frame;
  std::optional<TagPose> previous;
  long previous_index = -10, warm_not_ok = 0;
  std::vector<double> d_rotation, d_translation, own_error, warm_error, sd;
  while (source.read(frame)) {
    const cv::Mat1b image = frame.image;
    std::optional<PhotometricResult> own;
    for (const TagDetection& d : detector.detect(image)) {
      if (d.id != m.tag.id) continue;
      const std::vector<TagPose> poses =
          tag_pose_candidates(session.camera, d.corners, m.tag.size_m);
      if (poses.empty()) break;
      // The planar solution nearer the previous pose, as the tracker's
      // continuity picks it.
      TagPose start = poses[0];
      if (poses.size() > 1 && previous &&
          rotation_angle(poses[1].rotation, previous->rotation) <
              rotation_angle(poses[0].rotation, previous->rotation)) {
        start = poses[1];
      }
      const PhotometricResult r = refine(image, start);
      if (r.ok) {
        own = r;
        sd.push_back(std::sqrt(r.rotation_covariance().trace() / 3));
      }
      break;
    }
    TrackedFrame own_frame, warm_frame;
    own_frame.frame = warm_frame.frame = frame.index;
    own_frame.t = warm_frame.t = frame.t;
    if (own) own_frame = warm_frame = tracked(frame, *own);
    if (own && previous && frame.index - previous_index == 1) {
      const PhotometricResult warm = refine(image, *previous);
      if (warm.ok) {
        warm_frame = tracked(frame, warm);
        d_rotation.push_back(
            rotation_angle(warm.pose.rotation, own->pose.rotation));
        d_translation.push_back(
            (warm.pose.translation - own->pose.translation).norm());
        const auto i = static_cast<size_t>(frame.index);
        if (i < truth.size()) {
          own_error.push_back(
              rotation_angle(own->pose.rotation, truth[i].rotation));
          warm_error.push_back(
              rotation_angle(warm.pose.rotation, truth[i].rotation));
        }
      } else {
        ++warm_not_ok;
      }
    }
    own_track.push_back(own_frame);
    warm_track.push_back(warm_frame);
    previous = own ? std::optional(own->pose) : std::nullopt;
    previous_index = frame.index;
  }
  const SmoothingOptions smoothing;
  smooth_track(own_track, smoothing);
  smooth_track(warm_track, smoothing);
  std::vector<double> smoothed_rotation;
  for (size_t i = 0; i < own_track.size(); ++i) {
    if (!own_track[i].detected || !warm_track[i].detected) continue;
    smoothed_rotation.push_back(
        rotation_angle(own_track[i].rotation, warm_track[i].rotation));
  }
  fmt::print("{} ({} pixels{}): {} warm-started refinements not ok\n", dir,
             pixels, polish ? ", each refined twice" : "", warm_not_ok);
  constexpr double kDeg = 180 / M_PI;
  report("warm vs own start, rotation", d_rotation, kDeg, "deg");
  report("warm vs own start, translation", d_translation, 1e3, "mm");
  report("own start's error vs truth", own_error, kDeg, "deg");
  report("warm start's error vs truth", warm_error, kDeg, "deg");
  report("own start's rotation sd (rms axis)", sd, kDeg, "deg");
  report("smoothed: warm vs own, rotation", smoothed_rotation, kDeg, "deg");
  return 0;
}

}  // namespace
}  // namespace pushlab

int main(int argc, char** argv) {
  std::string dir;
  int pixels = 0;  // extract's budget at the session's frame rate
  bool polish = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--polish") == 0) {
      polish = true;
    } else if (std::strcmp(argv[i], "--pixels") == 0 && i + 1 < argc) {
      pixels = std::atoi(argv[++i]);
    } else if (dir.empty()) {
      dir = argv[i];
    } else {
      dir.clear();
      break;
    }
  }
  if (dir.empty() || pixels < 0) {
    std::fprintf(stderr,
                 "usage: start_bench SESSION [--pixels N (default: extract's "
                 "budget)] [--polish]\n");
    return 2;
  }
  try {
    return pushlab::run(dir, pixels, polish);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "start_bench: %s\n", e.what());
    return 2;
  }
}
