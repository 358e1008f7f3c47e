// The tracker on frames drawn with a rolling shutter (lib/synth's renderer,
// each band of 4 rows where the tag is when it is read): with the camera's
// line delay the poses are those of truth at the principal row's time, as
// precise as on frames drawn without a shear; without it the shear passes
// for a tilt.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "pushlab/io/session.h"
#include "pushlab/synth/tag_renderer.h"
#include "pushlab/track/tracker.h"
#include "test_support.h"

namespace pushlab {
namespace {

constexpr double kFps = 30;
constexpr double kSize = 0.04;
constexpr int kFrames = 16;

CameraModel camera_640() {
  CameraModel camera;
  camera.width = 640;
  camera.height = 480;
  camera.camera_matrix = cv::Matx33d(600, 0, 316, 0, 600, 243, 0, 0, 1);
  return camera;
}

// The tag, tilted 20 deg, moving 0.15 m/s right and 0.05 m/s down at
// 0.35 m (~260 px/s: ~1.2 px of shear over the tag's ~70 rows).
Eigen::Matrix3d truth_rotation() {
  return Eigen::AngleAxisd(20 * M_PI / 180,
                           Eigen::Vector3d(1, 0.3, 0).normalized())
      .toRotationMatrix();
}
Eigen::Vector3d truth_position(double t) {
  return Eigen::Vector3d(-0.04 + 0.15 * t, -0.02 + 0.05 * t, 0.35);
}

TagScene scene_at(double t) {
  TagScene scene;
  scene.object_tag.id = 3;
  scene.object_tag.size_m = kSize;
  const Eigen::AngleAxisd aa(truth_rotation());
  const Eigen::Vector3d v = aa.angle() * aa.axis();
  scene.object_tag.rvec = cv::Vec3d(v.x(), v.y(), v.z());
  const Eigen::Vector3d p = truth_position(t);
  scene.object_tag.tvec = cv::Vec3d(p.x(), p.y(), p.z());
  scene.face.size_m = {0.1, 0.1};
  return scene;
}

// The frames, drawn once into the test's scratch directory.
std::filesystem::path draw_frames(const CameraModel& camera, double delay) {
  const auto dir = test::fresh_dir("rolling-shutter-frames") / "frames";
  std::filesystem::create_directories(dir);
  const TagRenderer renderer(camera);
  Photometry photometry;
  photometry.blur_sigma_px = 0.6;
  photometry.noise_sigma = 1.0;
  std::mt19937_64 rng(7);
  for (int i = 0; i < kFrames; ++i) {
    const double t = i / kFps;
    RowBands bands;
    for (int j0 = 0; j0 < camera.height; j0 += bands.rows_per_band) {
      const double row = j0 + 0.5 * (bands.rows_per_band - 1);
      bands.scenes.push_back(scene_at(t + (row - camera.cy()) * delay));
    }
    const RenderedFrame frame =
        renderer.render(scene_at(t), photometry, rng, &bands);
    char name[32];
    std::snprintf(name, sizeof name, "%04d.png", i);
    cv::imwrite((dir / name).string(), frame.image);
  }
  return dir;
}

struct Errors {
  double rotation_deg = 0, position_mm = 0;  // medians over the frames
};

Errors track_errors(const std::filesystem::path& frames,
                    const CameraModel& camera) {
  Session session;
  session.dir = frames.parent_path().string();
  session.manifest.video.file = frames.filename().string();
  session.manifest.video.fps = kFps;
  session.manifest.tag.family = "tag36h11";
  session.manifest.tag.id = 3;
  session.manifest.tag.size_m = kSize;
  session.camera = camera;
  TrackOptions options;
  options.smooth = false;
  options.jobs = 1;
  const Track track = track_video(session, options);
  std::vector<double> rotation, position;
  for (const TrackedFrame& f : track.frames) {
    EXPECT_TRUE(f.detected) << f.frame;
    if (!f.detected) continue;
    rotation.push_back(
        Eigen::AngleAxisd(truth_rotation().transpose() * f.rotation).angle() *
        180 / M_PI);
    position.push_back((f.position_m - truth_position(f.t)).norm() * 1e3);
  }
  EXPECT_EQ(rotation.size(), static_cast<size_t>(kFrames));
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  return {median(rotation), median(position)};
}

TEST(RollingShutterTrack, LineDelayBringsThePosesToTheTruth) {
  CameraModel camera = camera_640();
  // The same motion drawn with a global shutter: what the tracker does
  // without any shear.
  const Errors unsheared = track_errors(draw_frames(camera, 0), camera);
  // Rows read top down, and bottom up (a camera mounted upside down).
  for (const double delay :
       {1 / (kFps * camera.height), -1 / (kFps * camera.height)}) {
    camera.line_delay_s = 0;
    const std::filesystem::path frames = draw_frames(camera, delay);
    const Errors global = track_errors(frames, camera);
    camera.line_delay_s = delay;
    const Errors corrected = track_errors(frames, camera);
    std::printf(
        "line delay %.3g s, median error: rotation %.3f -> %.3f deg (global "
        "shutter %.3f), position %.3f -> %.3f mm (%.3f)\n",
        delay, global.rotation_deg, corrected.rotation_deg,
        unsheared.rotation_deg, global.position_mm, corrected.position_mm,
        unsheared.position_mm);
    EXPECT_GT(global.rotation_deg, 0.3);  // the shear matters
    // The refinement models the shear the corners' motion predicts, and
    // the track's central difference corrects the rest: about as precise
    // as without a shear (0.052 and 0.101 deg against 0.055; the first
    // order alone left 7 % of it, 0.21 deg).
    EXPECT_LT(corrected.rotation_deg, 0.05 * global.rotation_deg);
    EXPECT_LT(corrected.rotation_deg, 2 * unsheared.rotation_deg);
    EXPECT_LT(corrected.position_mm, 1.5 * unsheared.position_mm);
  }
}

}  // namespace
}  // namespace pushlab
