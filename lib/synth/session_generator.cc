#include "pushlab/synth/session_generator.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>
#include <tbb/global_control.h>
#include <tbb/parallel_pipeline.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <random>
#include <stdexcept>

#include "pushlab/io/camera_model.h"
#include "pushlab/io/csv_writer.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/jobs.h"
#include "pushlab/io/progress.h"
#include "pushlab/io/session_manifest.h"
#include "pushlab/synth/biotac_log_writer.h"
#include "pushlab/synth/h264_writer.h"
#include "pushlab/synth/protocol.h"
#include "pushlab/synth/session_bag.h"
#include "pushlab/synth/tag_renderer.h"
#include "pushlab/synth/timeline.h"
#include "pushlab/synth/truth_features.h"

namespace pushlab {
namespace {

constexpr double kBiotacRate = 100.0;                       // Hz
const std::array<double, 3> kObjectOffset{0.0, 0.0, 0.02};  // box centre

constexpr double kBagStartTime = 1.6e9;  // s since 1970, September 2020

void expect_one_of(const std::string& field, const std::string& value,
                   const std::vector<std::string>& allowed) {
  if (std::find(allowed.begin(), allowed.end(), value) != allowed.end()) return;
  throw SettingError::of(field, fmt::format("expected {}, got '{}'",
                                            fmt::join(allowed, " | "), value));
}

// The options of one format have their defaults in the other: a bag holds
// the video, calibration and BioTac log as messages, files have no bag.
void check_format_options(const SynthOptions& options) {
  expect_one_of("format", options.format, {"files", "bag"});
  expect_one_of("bag_image", options.bag_image, {"raw", "jpeg", "png"});
  expect_one_of("bag_compression", options.bag_compression,
                {"none", "bz2", "lz4"});
  expect_one_of("biotac_layout", options.biotac_layout,
                {"current", "no-electrodes"});
  expect_one_of("bag_pushes", options.bag_pushes, {"topic", "csv"});
  const bool bag = options.format == "bag";
  const SynthOptions defaults;
  const auto only_with = [&](const std::string& field, bool is_default,
                             const char* format) {
    if (!is_default) {
      throw SettingError({field, "format"},
                         fmt::format("{{0}}: only with {{1}} {}", format));
    }
  };
  if (bag) {
    only_with("video", options.video == defaults.video, "files");
    only_with("camera_form", options.camera_form == defaults.camera_form,
              "files");
    only_with("biotac_form", options.biotac_form == defaults.biotac_form,
              "files");
  } else {
    only_with("bag_image", options.bag_image == defaults.bag_image, "bag");
    only_with("bag_compression",
              options.bag_compression == defaults.bag_compression, "bag");
    only_with("biotac_layout", options.biotac_layout == defaults.biotac_layout,
              "bag");
    only_with("bag_pushes", options.bag_pushes == defaults.bag_pushes, "bag");
  }
  if (options.start_time_s) {
    const double s = *options.start_time_s;
    // A bag's stamps are uint32 seconds, and ROS time 0 is no stamp.
    const double low = bag ? 1.0 : 0.0;
    if (!(s >= low && s <= 4.0e9)) {
      throw SettingError::of(
          "start_time_s",
          fmt::format("expected {}..4e9 s, got {}", bag ? "1" : "0", s));
    }
  }
}

SessionBagSettings bag_settings(const SynthOptions& options, double start_s) {
  SessionBagSettings settings;
  settings.compression = options.bag_compression;
  settings.image = options.bag_image;
  settings.biotac_layout = options.biotac_layout == "no-electrodes"
                               ? BiotacLayout::kNoElectrodes
                               : BiotacLayout::kCurrent;
  settings.start_ns = std::llround(start_s * 1e9);
  settings.seed = options.seed;
  return settings;
}

}  // namespace

void check_synth_options(const SynthOptions& options) {
  if (options.width < 160 || options.height < 120 || options.width > 4096 ||
      options.height > 4096) {
    throw SettingError::of(
        "resolution",
        fmt::format("expected WxH between 160x120 and 4096x4096, got {}x{}",
                    options.width, options.height));
  }
  if (!(options.fps >= 5 && options.fps <= 240)) {
    throw SettingError::of("fps",
                           fmt::format("expected 5..240, got {}", options.fps));
  }
  if (!(options.duration_scale >= 0.1 && options.duration_scale <= 2)) {
    throw SettingError::of(
        "duration_scale",
        fmt::format("expected 0.1..2, got {}", options.duration_scale));
  }
  if (!(options.noise >= 0 && options.noise <= 10) ||
      !(options.occlusion >= 0 && options.occlusion <= 10) ||
      !(options.variation >= 0 && options.variation <= 10)) {
    throw SettingError({"noise", "occlusion", "variation"},
                       "{0}, {1} and {2}: expected 0..10");
  }
  if (options.format == "files" && options.video == "mp4" &&
      (options.width % 2 || options.height % 2)) {
    throw SettingError::of(
        "resolution",
        fmt::format("expected an even width and height (H.264), got {}x{}",
                    options.width, options.height));
  }
  if (options.tag_id < 0 || options.tag_id > 500) {
    throw SettingError::of(
        "tag_id", fmt::format("expected 0..500, got {}", options.tag_id));
  }
  if (options.group && options.group->empty()) {
    throw SettingError::of("group", "expected a non-empty name");
  }
  if (!(options.line_delay_s >= 0 &&
        options.line_delay_s * options.height * options.fps <= 1)) {
    throw SettingError::of(
        "line_delay",
        fmt::format("expected 0 or more seconds, the whole frame read within "
                    "one frame period (<= {:.3g} s at {}x{}, {} fps), got {}",
                    1 / (options.height * options.fps), options.width,
                    options.height, options.fps, options.line_delay_s));
  }
  if (options.bundle < 0 || options.bundle > 4) {
    throw SettingError::of(
        "bundle", fmt::format("expected 0..4 tags, got {}", options.bundle));
  }
  if (options.bundle_cover_s &&
      (options.bundle < 2 ||
       !((*options.bundle_cover_s)[0] < (*options.bundle_cover_s)[1]))) {
    throw SettingError::of("bundle_cover_s",
                           "expected START,END with START < END, and a "
                           "bundle of 2 or more tags");
  }
  check_format_options(options);
}

std::vector<SessionManifest::BundleTag> synth_bundle_layout(
    const SynthOptions& options) {
  std::vector<SessionManifest::BundleTag> layout;
  if (options.bundle < 2) return layout;
  // The tag image is 10/8 of the detected edge; 0.13 m of the 0.14 m face.
  constexpr double kGap = 0.005, kLength = 0.13;
  const int n = options.bundle;
  const double size =
      std::min(options.tag_size_m, (kLength - (n - 1) * kGap) / (1.25 * n));
  const double pitch = 1.25 * size + kGap;
  for (int k = 0; k < n; ++k) {
    SessionManifest::BundleTag tag;
    tag.id = options.tag_id + k;
    tag.size_m = size;
    tag.position_m = {(k - (n - 1) / 2.0) * pitch, 0, k == 0 ? 0 : -1e-4};
    layout.push_back(tag);
  }
  return layout;
}

double synth_start_time(const SynthOptions& options) {
  if (options.start_time_s) return *options.start_time_s;
  return options.format == "bag" ? kBagStartTime : 0.0;
}

namespace {

// The thesis's webcam: 640x480 with a ~56 deg horizontal field of view; other
// resolutions keep the same field of view along the width.
CameraModel make_camera(const SynthOptions& options, std::mt19937_64& rng) {
  CameraModel camera;
  camera.width = options.width;
  camera.height = options.height;
  const double f = 0.94 * options.width;
  camera.camera_matrix =
      cv::Matx33d(f, 0, 0.5 * options.width - 0.006 * options.width, 0, f,
                  0.5 * options.height + 0.006 * options.height, 0, 0, 1);
  bool distorted = options.distortion == "on";
  if (options.distortion == "auto") distorted = (rng() % 2) == 1;
  if (distorted) {
    camera.distortion = {-0.11, 0.06, 0.0008, -0.0005, -0.01};
  } else {
    camera.distortion = {0, 0, 0, 0, 0};
  }
  camera.line_delay_s = options.line_delay_s;
  return camera;
}

std::vector<double> frame_times(const SynthOptions& options, double duration,
                                std::mt19937_64& rng) {
  std::vector<double> t;
  const double dt = 1.0 / options.fps;
  if (!options.irregular_timestamps) {
    const long n = static_cast<long>(std::floor(duration * options.fps));
    for (long i = 0; i < n; ++i) t.push_back(i * dt);
    return t;
  }
  // A webcam's real clock: jittered intervals and now and then a dropped frame.
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  double now = 0.0;
  while (now < duration) {
    t.push_back(std::round(now * 1e5) / 1e5);
    const double step = dt * (1.0 + 0.25 * (2 * uniform(rng) - 1));
    now += uniform(rng) < 0.02 ? step + dt : step;
  }
  return t;
}

std::vector<double> biotac_times(double duration, double noise,
                                 std::mt19937_64& rng) {
  std::normal_distribution<double> jitter(0.0, 0.0004);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  // A couple of short dropouts (< 100 ms: reported, never fatal).
  std::vector<std::pair<double, double>> dropouts;
  if (noise > 0) {
    for (int k = 0; k < 2; ++k) {
      const double at = duration * (0.2 + 0.6 * uniform(rng));
      dropouts.emplace_back(at, at + 0.03 + 0.03 * uniform(rng));
    }
  }
  std::vector<double> t;
  const long n = static_cast<long>(std::floor(duration * kBiotacRate));
  for (long j = 0; j < n; ++j) {
    double v = 0.005 + j / kBiotacRate + jitter(rng);
    bool dropped = false;
    for (const auto& [a, b] : dropouts) dropped |= (v >= a && v < b);
    if (dropped) continue;
    // Times to 10 us, as a logger stamps them (and short in the file); truth
    // uses the same rounded times.
    v = std::round(v * 1e5) / 1e5;
    if (!t.empty() && v <= t.back() + 1e-4) v = t.back() + 1e-4;
    t.push_back(v);
  }
  return t;
}

cv::Vec3d to_cv(const Eigen::Vector3d& vector) {
  return {vector.x(), vector.y(), vector.z()};
}

// Fingers seen from below, and now and then one over the tag.
struct OcclusionEvent {
  double t_begin, t_end;
  double angle;  // direction it comes from (image), rad
  double depth;  // how far over the tag, in tag half-sizes
};

std::vector<OcclusionEvent> occlusion_events(double duration, double level,
                                             std::mt19937_64& rng) {
  std::vector<OcclusionEvent> events;
  if (level <= 0) return events;
  std::exponential_distribution<double> gap(level / 40.0);  // ~1 per 40 s
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  double t = 3.0 + gap(rng);
  while (t < duration - 1.0) {
    const double length = 0.4 + 0.8 * uniform(rng);
    events.push_back(
        {t, t + length, 2 * M_PI * uniform(rng), 0.3 + 0.5 * uniform(rng)});
    t += length + gap(rng);
  }
  return events;
}

cv::Point2d project(const CameraModel& camera, const Eigen::Vector3d& point) {
  std::vector<cv::Point3d> in{{point.x(), point.y(), point.z()}};
  std::vector<cv::Point2d> out;
  cv::projectPoints(in, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0),
                    camera.camera_matrix, camera.distortion, out);
  return out[0];
}

struct FrameJob {
  long index = 0;
  TagScene scene;
  Photometry photometry;
  std::optional<RowBands> bands;  // a rolling shutter
  RenderedFrame frame;
};

SessionManifest make_manifest(const SynthOptions& options,
                              const Protocol& protocol,
                              const CameraModel& camera, double start_s) {
  const double k = options.duration_scale;
  SessionManifest m;
  m.name = fmt::format("{}-{}-s{}", options.experiment, protocol.manipulation,
                       options.seed);
  m.experiment = options.experiment;
  m.manipulation = protocol.manipulation;
  m.support_model = protocol.support_model;
  m.push_finger = protocol.push_finger;
  if (!protocol.spring_finger.empty()) m.spring_finger = protocol.spring_finger;
  // Table 4.2 compares an enhanced with a virtual-frame session of one group.
  m.group = options.group;
  if (!m.group && (options.experiment == "enhanced" ||
                   options.experiment == "virtual-frame")) {
    m.group = "generated-" + protocol.manipulation;
  }
  m.expected_axis = {protocol.expected_axis[0], protocol.expected_axis[1],
                     protocol.expected_axis[2]};
  m.camera = "camera.yaml";
  m.video.file = options.video == "frames" ? "frames"
                 : options.video == "avi"  ? "video.avi"
                                           : "video.mp4";
  if (options.irregular_timestamps) m.video.timestamps = "video_timestamps.csv";
  m.video.fps = options.fps;
  m.video.start_time = start_s;
  m.tag.family = "tag36h11";
  m.tag.id = options.tag_id;
  m.tag.size_m = options.tag_size_m;
  m.tag.object_offset_m = kObjectOffset;
  m.tag.bundle = synth_bundle_layout(options);
  m.biotac.file = "biotac.csv";
  m.biotac.clock_offset_s = options.clock_offset_s;
  m.biotac.fingers = {"ff", "mf", "rf", "lf", "th"};
  m.pushes = "pushes.csv";
  if (options.format == "bag") {
    // One bag: header stamps are the stream times (bag.time: header).
    m.bag = SessionManifest::Bag{"session.bag", "header"};
    m.camera_topic = kBagCameraInfoTopic;
    m.video.topic =
        options.bag_image == "raw" ? kBagImageTopic : kBagCompressedImageTopic;
    m.biotac.topic = kBagTactileTopic;
    if (options.bag_pushes == "topic") m.pushes_topic = kBagPushTopic;
  }
  m.timing.baseline_s = {-0.3, 0.0};
  m.timing.samples_s = {0.0, 1.7 * k, 3.5 * k, 7.0 * k};
  m.timing.window_s = {0.0, 7.0 * k};
  m.notes_yaml = fmt::format(
      "generated_by: pushlab synth\nseed: {}\nduration_scale: {}\n"
      "camera_distortion: {}\n",
      options.seed, k, camera.distortion[0] != 0 ? "on" : "off");
  return m;
}

// The command log, t_start on the session clock.
std::vector<PushCommand> push_commands(const Timeline& timeline,
                                       bool has_spring) {
  std::vector<PushCommand> pushes;
  for (const auto& p : timeline.pushes()) {
    PushCommand c;
    c.push_id = p.push_id;
    c.t_start = p.t_start;
    c.theta_deg = p.plan.theta_deg;
    c.alpha_deg = p.plan.alpha_deg;
    c.distance_mm = p.plan.distance_mm;
    c.sequence = p.plan.sequence;
    c.repeat = p.plan.repeat;
    c.label = p.plan.label;
    if (has_spring) {
      c.spring_disp_mm = std::round(p.outcome.spring_disp_mm * 1000) / 1000;
    }
    pushes.push_back(c);
  }
  return pushes;
}

// pushes.csv: the command log, from `start_s` on.
std::string push_log(const std::vector<PushCommand>& pushes, bool has_spring,
                     double start_s) {
  std::vector<std::string> push_header{"push_id",   "t_start",     "theta_deg",
                                       "alpha_deg", "distance_mm", "sequence",
                                       "repeat",    "label"};
  if (has_spring) push_header.push_back("spring_disp_mm");
  CsvWriter pushes_csv(push_header);
  for (const PushCommand& p : pushes) {
    pushes_csv.cell(p.push_id)
        .cell(p.t_start + start_s)
        .cell(p.theta_deg)
        .cell(p.alpha_deg)
        .cell(p.distance_mm)
        .cell(p.sequence)
        .cell(*p.repeat)
        .cell(p.label);
    if (has_spring) pushes_csv.cell(p.spring_disp_mm);
    pushes_csv.end_row();
  }
  return pushes_csv.text();
}

// The noise-free PDC of every finger at the BioTac times.
std::map<std::string, std::vector<double>> clean_pdc(
    const Timeline& timeline, const std::vector<double>& biotac_t) {
  std::map<std::string, std::vector<double>> clean;
  for (const auto& f : finger_names()) {
    auto& v = clean[f];
    v.reserve(biotac_t.size());
    for (double t : biotac_t) v.push_back(timeline.pdc(f, t));
  }
  return clean;
}

// The noise-free object pose of every frame.
struct FramePoses {
  std::vector<Eigen::Matrix3d> rotation;
  std::vector<Eigen::Vector3d> position;
};

FramePoses frame_poses(const Timeline& timeline,
                       const std::vector<double>& frame_t) {
  FramePoses poses;
  poses.rotation.resize(frame_t.size());
  poses.position.resize(frame_t.size());
  for (size_t i = 0; i < frame_t.size(); ++i) {
    timeline.object_pose(frame_t[i], poses.rotation[i], poses.position[i]);
  }
  return poses;
}

// What every frame's scene shares: lighting, the distractor tag and seeds.
struct SceneConstants {
  double light_phase = 0;
  cv::Vec2d gradient;
  TagPlacement distractor;
  uint64_t texture_seed = 0;
  uint64_t noise_seed = 0;  // of the per-frame image noise
};

// The distractor tag, fixed in the lower left of the image.
TagPlacement distractor_tag(const SynthOptions& options,
                            const CameraModel& camera) {
  TagPlacement distractor;
  distractor.id = (options.tag_id + 5) % 500;
  distractor.size_m = 0.03;
  const double z = 0.32;
  const double u = 0.13 * options.width, v = 0.80 * options.height;
  distractor.tvec = cv::Vec3d((u - camera.cx()) * z / camera.fx(),
                              (v - camera.cy()) * z / camera.fy(), z);
  distractor.rvec = cv::Vec3d(0.05, -0.08, 0.6);
  return distractor;
}

SceneConstants draw_scene_constants(const SynthOptions& options,
                                    const CameraModel& camera,
                                    std::mt19937_64& rng) {
  SceneConstants constants;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  constants.light_phase = 2 * M_PI * uniform(rng);
  const cv::Vec2d gradient(0.12 * (uniform(rng) - 0.5),
                           0.12 * (uniform(rng) - 0.5));
  constants.gradient = gradient;
  constants.distractor = distractor_tag(options, camera);
  constants.texture_seed = rng();
  constants.noise_seed = rng();
  return constants;
}

// Builds the scene of each frame from its noise-free pose.
class SceneMaker {
 public:
  SceneMaker(const SynthOptions& options, const Protocol& protocol,
             const Timeline& timeline, const CameraModel& camera,
             const std::vector<double>& frame_t, const FramePoses& poses,
             const std::vector<OcclusionEvent>& events,
             const SceneConstants& constants)
      : options_(options),
        protocol_(protocol),
        timeline_(timeline),
        camera_(camera),
        frame_t_(frame_t),
        poses_(poses),
        events_(events),
        constants_(constants),
        offset_(kObjectOffset[0], kObjectOffset[1], kObjectOffset[2]),
        px_(options.width / 640.0),
        bundle_(synth_bundle_layout(options)) {}

  FrameJob operator()(long index) const;

 private:
  // The planes of the scene (object tag and face, distractor, bundle) with
  // the object at this pose.
  TagScene planar_scene(double t, const Eigen::Matrix3d& r,
                        const Eigen::Vector3d& position) const;
  // Per band of rows, the planes where they are when the band is read.
  RowBands row_bands(double t) const;
  // A point of the box face below the tag, in tag coordinates (x, y).
  cv::Point2d face_point(const Eigen::Vector3d& tag_centre,
                         const Eigen::Matrix3d& rotation, double x,
                         double y) const {
    return project(camera_,
                   tag_centre + rotation * Eigen::Vector3d(x, y, -0.004));
  }
  void add_fingers(double t, const Eigen::Vector3d& tag_centre,
                   const Eigen::Matrix3d& rotation, const cv::Point2d& centre,
                   TagScene& scene) const;
  void add_occlusions(double t, const Eigen::Vector3d& tag_centre,
                      const cv::Point2d& centre, TagScene& scene) const;
  void place_bundle(double t, const Eigen::Vector3d& origin,
                    const Eigen::Matrix3d& rotation, TagScene& scene) const;

  const SynthOptions& options_;
  const Protocol& protocol_;
  const Timeline& timeline_;
  const CameraModel& camera_;
  const std::vector<double>& frame_t_;
  const FramePoses& poses_;
  const std::vector<OcclusionEvent>& events_;
  const SceneConstants& constants_;
  const Eigen::Vector3d offset_;  // tag centre to object origin
  const double px_;               // finger sizes follow the resolution
  const std::vector<SessionManifest::BundleTag> bundle_;
};

TagScene SceneMaker::planar_scene(double t, const Eigen::Matrix3d& r,
                                  const Eigen::Vector3d& position) const {
  TagScene scene;
  const Eigen::Vector3d tag_centre = position - r * offset_;
  const Eigen::AngleAxisd aa(r);
  scene.object_tag.family = "tag36h11";
  scene.object_tag.id = options_.tag_id;
  scene.object_tag.size_m = options_.tag_size_m;
  scene.object_tag.rvec = to_cv(aa.axis() * aa.angle());
  scene.object_tag.tvec = to_cv(tag_centre);
  scene.face.size_m = {0.14, 0.05};
  scene.texture_seed = constants_.texture_seed;
  if (options_.plain_background) scene.background_texture_amplitude = 0;
  if (options_.distractor) scene.distractors.push_back(constants_.distractor);
  if (!bundle_.empty()) place_bundle(t, tag_centre, r, scene);
  return scene;
}

RowBands SceneMaker::row_bands(double t) const {
  RowBands bands;
  const int rows = bands.rows_per_band;
  for (int j0 = 0; j0 < camera_.height; j0 += rows) {
    const double row = j0 + 0.5 * (std::min(rows, camera_.height - j0) - 1);
    const double tb = t + (row - camera_.cy()) * options_.line_delay_s;
    Eigen::Matrix3d r;
    Eigen::Vector3d position;
    timeline_.object_pose(tb, r, position);
    bands.scenes.push_back(planar_scene(tb, r, position));
  }
  return bands;
}

FrameJob SceneMaker::operator()(long index) const {
  FrameJob job;
  job.index = index;
  const double t = frame_t_[index];
  const Eigen::Matrix3d& r = poses_.rotation[index];
  const Eigen::Vector3d tag_centre = poses_.position[index] - r * offset_;
  job.scene = planar_scene(t, r, poses_.position[index]);
  if (options_.line_delay_s > 0) job.bands = row_bands(t);
  const cv::Point2d centre = face_point(tag_centre, r, 0, 0);
  add_fingers(t, tag_centre, r, centre, job.scene);
  add_occlusions(t, tag_centre, centre, job.scene);
  job.photometry.gain =
      1.0 + 0.08 * std::sin(2 * M_PI * t / 45.0 + constants_.light_phase);
  job.photometry.gradient = constants_.gradient;
  job.photometry.blur_sigma_px = 0.6 * px_;
  job.photometry.noise_sigma = 2.0 * options_.noise;
  return job;
}

// Thumb on one long side of the box, index and ring on the other; the push
// finger follows its push.
void SceneMaker::add_fingers(double t, const Eigen::Vector3d& tag_centre,
                             const Eigen::Matrix3d& rotation,
                             const cv::Point2d& centre, TagScene& scene) const {
  const double progress = timeline_.push_progress(t);
  struct Tip {
    double x, y;
    bool pusher;
  };
  const std::vector<Tip> tips{{0.0, 0.029, protocol_.push_finger == "th"},
                              {-0.035, -0.029, protocol_.push_finger == "ff"},
                              {0.035, -0.029, false}};
  for (const Tip& tip : tips) {
    const double shift = tip.pusher ? 0.004 * progress : 0.0;
    const cv::Point2d a =
        face_point(tag_centre, rotation, tip.x + shift, tip.y * 1.05);
    cv::Point2d dir = a - centre;
    dir *= 1.0 / std::max(1e-9, std::hypot(dir.x, dir.y));
    CapsuleOccluder c;
    c.radius_px = 24 * px_;
    c.p0 = a + dir * (c.radius_px + 2 * px_);
    c.p1 = c.p0 + dir * (150 * px_);
    c.albedo = 0.5;
    scene.capsules.push_back(c);
  }
}

// The bundle's first tag is the face's own (layer 0, the face centred on the
// bundle origin); the others are stickers, drawn as tags without paper
// margin just in front of the face. With bundle_cover_s a finger tip covers
// the first tag.
void SceneMaker::place_bundle(double t, const Eigen::Vector3d& origin,
                              const Eigen::Matrix3d& rotation,
                              TagScene& scene) const {
  scene.distractor_margin_cells = 0;
  for (size_t k = 0; k < bundle_.size(); ++k) {
    const SessionManifest::BundleTag& b = bundle_[k];
    const Eigen::Vector3d p(b.position_m[0], b.position_m[1], b.position_m[2]);
    TagPlacement tag = scene.object_tag;
    tag.id = b.id;
    tag.size_m = b.size_m;
    tag.tvec = to_cv(origin + rotation * p);
    if (k == 0) {
      scene.object_tag = tag;
      scene.face.centre_m = {-p.x(), -p.y()};
    } else {
      scene.distractors.push_back(tag);
    }
  }
  const auto& cover = options_.bundle_cover_s;
  if (cover && t >= (*cover)[0] && t <= (*cover)[1]) {
    const Eigen::Vector3d c =
        origin + rotation * Eigen::Vector3d(bundle_[0].position_m[0], 0, 0);
    EllipseOccluder finger;
    finger.centre = project(camera_, c);
    const double r = 0.8 * bundle_[0].size_m * camera_.fx() / c.z();
    finger.semi_axes_px = {r, 1.3 * r};
    finger.albedo = 0.5;
    scene.ellipses.push_back(finger);
  }
}

// The fingers over the tag during the occlusion events around t.
void SceneMaker::add_occlusions(double t, const Eigen::Vector3d& tag_centre,
                                const cv::Point2d& centre,
                                TagScene& scene) const {
  for (const auto& e : events_) {
    if (t < e.t_begin || t > e.t_end) continue;
    const double f = std::sin(M_PI * (t - e.t_begin) / (e.t_end - e.t_begin));
    const cv::Point2d dir(std::cos(e.angle), std::sin(e.angle));
    const double half =
        0.5 * options_.tag_size_m * camera_.fx() / tag_centre.z();
    CapsuleOccluder c;
    c.radius_px = 16 * px_;
    c.p0 = centre + dir * (half * (1.0 - e.depth * f) + c.radius_px);
    c.p1 = c.p0 + dir * (200 * px_);
    c.albedo = 0.45;
    scene.capsules.push_back(c);
  }
}

// OpenCV's AVI writer does not report a failed write (a full disk): the file
// must be as long as its RIFF chunks say, each chunk's size in its header
// (patched in place when the writer closes). `name` is for the message.
void check_avi_whole(const std::string& path,
                     const std::filesystem::path& name) {
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  const auto size =
      static_cast<std::uint64_t>(std::filesystem::file_size(path, ec));
  std::uint64_t at = 0;
  while (!ec && at + 8 <= size) {
    char header[8];
    in.seekg(static_cast<std::streamoff>(at));
    if (!in.read(header, 8) || std::memcmp(header, "RIFF", 4) != 0) break;
    std::uint32_t length = 0;
    std::memcpy(&length, header + 4, 4);
    at += 8 + length + (length & 1);
  }
  if (ec || at != size) {
    throw OutputError(fmt::format(
        "{}: cannot write (its {} bytes do not end where its RIFF headers "
        "say, at {}: cut short by a full disk or a file size limit?)",
        name.string(), ec ? 0 : size, at));
  }
}

// MP4 through our own libx264 writer (deterministic), AVI as MJPG through
// OpenCV (every frame its own JPEG), a directory of PNG frames, or the
// session's bag.
class VideoOutput {
 public:
  VideoOutput(const SynthOptions& options, const std::string& file,
              OutputDir& out, SessionBagWriter* bag)
      : options_(options), out_(out), bag_(bag) {
    if (bag) return;
    if (options.video == "mp4") {
      h264_ = std::make_unique<H264Writer>(
          out.path(file).string(), options.width, options.height, options.fps);
    } else if (options.video == "avi") {
      avi_file_ = file;
      const std::string path = out.path(file).string();
      mjpg_.open(path, cv::CAP_FFMPEG,
                 cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), options.fps,
                 cv::Size(options.width, options.height), false);
      if (!mjpg_.isOpened()) {
        throw std::runtime_error(
            fmt::format("{}: cannot open the MJPG encoder", path));
      }
    } else {
      out.path("frames/.keep");
    }
  }

  void write(long index, const cv::Mat1b& image) {
    if (bag_) {
      bag_->write_frame(index, image);
    } else if (options_.video == "frames") {
      // Encoded here and written by OutputDir, which reports a short write
      // (cv::imwrite leaves a cut file under a full disk and says nothing).
      std::vector<std::uint8_t> png;
      if (!cv::imencode(".png", image, png)) {
        throw std::runtime_error(
            fmt::format("cannot encode frame {} as PNG", index));
      }
      out_.write_text(fmt::format("frames/frame_{:06}.png", index),
                      std::string(png.begin(), png.end()));
    } else if (h264_) {
      h264_->write(image);
    } else {
      mjpg_.write(image);
    }
  }

  // Closes the bag too: its last messages and its index.
  void close() {
    if (bag_) bag_->close();
    if (h264_) h264_->close();
    if (mjpg_.isOpened()) {
      mjpg_.release();
      check_avi_whole(out_.path(avi_file_).string(), out_.dir() / avi_file_);
    }
    std::filesystem::remove(out_.path("frames/.keep"));
  }

 private:
  const SynthOptions& options_;
  OutputDir& out_;
  SessionBagWriter* bag_;
  std::unique_ptr<H264Writer> h264_;
  cv::VideoWriter mjpg_;
  std::string avi_file_;
};

// What the renderer reports of every frame, for truth/frames.csv.
struct FrameVisibility {
  std::vector<double> occluded;
  std::vector<char> in_view;
};

// Renders every frame in parallel and writes them in order.
FrameVisibility render_video(const SynthOptions& options,
                             const CameraModel& camera,
                             const SceneMaker& make_scene, uint64_t noise_seed,
                             long total, VideoOutput& video) {
  const TagRenderer renderer(camera);
  FrameVisibility visibility;
  visibility.occluded.assign(total, 0.0);
  visibility.in_view.assign(total, 0);
  Progress progress_bar("synth: rendering", total, options.progress);
  long next = 0;
  const size_t tokens = 2 * static_cast<size_t>(all_cores());
  tbb::parallel_pipeline(
      tokens,
      tbb::make_filter<void, std::shared_ptr<FrameJob>>(
          tbb::filter_mode::serial_in_order,
          [&](tbb::flow_control& fc) -> std::shared_ptr<FrameJob> {
            if (next >= total) {
              fc.stop();
              return nullptr;
            }
            return std::make_shared<FrameJob>(make_scene(next++));
          }) &
          tbb::make_filter<std::shared_ptr<FrameJob>,
                           std::shared_ptr<FrameJob>>(
              tbb::filter_mode::parallel,
              [&](std::shared_ptr<FrameJob> job) {
                // Each frame's noise depends on the seed and its index only.
                std::mt19937_64 frame_rng(
                    noise_seed ^ (0x9E3779B97F4A7C15ULL *
                                  static_cast<uint64_t>(job->index + 1)));
                job->frame =
                    renderer.render(job->scene, job->photometry, frame_rng,
                                    job->bands ? &*job->bands : nullptr);
                return job;
              }) &
          tbb::make_filter<std::shared_ptr<FrameJob>, void>(
              tbb::filter_mode::serial_in_order,
              [&](std::shared_ptr<FrameJob> job) {
                video.write(job->index, job->frame.image);
                visibility.occluded[job->index] = job->frame.occluded_fraction;
                visibility.in_view[job->index] = job->frame.tag_in_view;
                progress_bar.update(job->index + 1);
              }));
  progress_bar.finish();
  return visibility;
}

void write_timestamps(const std::vector<double>& frame_t, OutputDir& out) {
  CsvWriter w({"frame", "t"});
  for (size_t i = 0; i < frame_t.size(); ++i) {
    w.cell(static_cast<long long>(i)).cell(frame_t[i]);
    w.end_row();
  }
  out.write_text("video_timestamps.csv", w.text());
}

// truth/poses.csv: the object pose of every frame.
std::string truth_poses(const std::vector<double>& frame_t,
                        const FramePoses& frame_pose) {
  CsvWriter poses({"t", "rx", "ry", "rz", "tx", "ty", "tz"});
  for (size_t i = 0; i < frame_t.size(); ++i) {
    const Eigen::AngleAxisd aa(frame_pose.rotation[i]);
    const Eigen::Vector3d v = aa.axis() * aa.angle();
    const Eigen::Vector3d& position = frame_pose.position[i];
    poses.cell(frame_t[i])
        .cell(v.x())
        .cell(v.y())
        .cell(v.z())
        .cell(position.x())
        .cell(position.y())
        .cell(position.z());
    poses.end_row();
  }
  return poses.text();
}

// truth/frames.csv: what the renderer saw of the tag.
std::string truth_frames(const std::vector<double>& frame_t,
                         const FrameVisibility& visibility) {
  CsvWriter frames({"frame", "t", "tag_in_view", "occluded_frac"});
  for (size_t i = 0; i < frame_t.size(); ++i) {
    frames.cell(static_cast<long long>(i))
        .cell(frame_t[i])
        .cell(static_cast<long long>(visibility.in_view[i]))
        .cell(visibility.occluded[i]);
    frames.end_row();
  }
  return frames.text();
}

// truth/pushes.csv: the features of every push from the noise-free signals.
std::string truth_pushes(const Timeline& timeline,
                         const SessionManifest& manifest,
                         const TruthSignals& signals, bool has_spring) {
  TruthTiming timing;
  timing.baseline_s = manifest.timing.baseline_s;
  timing.samples_s = manifest.timing.samples_s;
  timing.window_s = manifest.timing.window_s;
  const Eigen::Vector3d axis(manifest.expected_axis[0],
                             manifest.expected_axis[1],
                             manifest.expected_axis[2]);
  CsvWriter truth({"push_id", "pk1", "pk2", "pk3", "pk4", "vr_x", "vr_y",
                   "vr_z", "delta_deg", "trans_mm", "rot_deg", "yaw_deg",
                   "pitch_deg", "roll_deg", "slip", "spring_pdc"});
  for (const auto& p : timeline.pushes()) {
    const TruthFeatures f =
        compute_truth_features(signals, p.t_start, timing, axis);
    truth.cell(p.push_id).cell(f.pk1).cell(f.pk2).cell(f.pk3).cell(f.pk4);
    for (int c = 0; c < 3; ++c) {
      truth.cell(f.vr ? std::optional<double>((*f.vr)[c]) : std::nullopt);
    }
    truth.cell(f.delta_deg)
        .cell(f.trans_mm)
        .cell(f.rot_deg)
        .cell(f.yaw_deg)
        .cell(f.pitch_deg)
        .cell(f.roll_deg)
        .cell(static_cast<long long>(p.outcome.slip))
        .cell(has_spring ? std::optional<double>(p.outcome.spring_pdc)
                         : std::nullopt);
    truth.end_row();
  }
  return truth.text();
}

// truth/disturbances.csv: the pokes (section 4.7), each with the push it
// falls in; header only for experiments without pokes.
std::string truth_disturbances(const Timeline& timeline, double start_s) {
  CsvWriter truth({"t", "kind", "push_id"});
  for (const Poke& poke : timeline.pokes()) {
    truth.cell(poke.t + start_s).cell(poke.during_grasp ? "grasp" : "push");
    std::string push_id;
    for (const auto& p : timeline.pushes()) {
      if (!poke.during_grasp && poke.t >= p.t_start && poke.t < p.t_end)
        push_id = std::to_string(p.push_id);
    }
    truth.cell(push_id);
    truth.end_row();
  }
  return truth.text();
}

}  // namespace

Protocol synth_protocol(const SynthOptions& options) {
  check_synth_options(options);
  Protocol protocol = make_protocol(options.experiment, options.manipulation);
  truncate_protocol(protocol, options.max_pushes);
  return protocol;
}

// The draws from the seed's generator happen in a fixed order (timeline,
// camera, frame and BioTac times, occlusions, PDC noise, scene constants):
// the same seed makes the same session, as files or as a bag.
void generate_session(const SynthOptions& options, OutputDir& out) {
  const Protocol protocol = synth_protocol(options);
  std::mt19937_64 rng(options.seed);
  const Timeline timeline(protocol, options.duration_scale, options.variation,
                          rng);
  const CameraModel camera = make_camera(options, rng);
  const double duration = timeline.duration();
  const std::vector<double> frame_t = frame_times(options, duration, rng);
  const std::vector<double> biotac_t =
      biotac_times(duration, options.noise, rng);
  const auto events = occlusion_events(duration, options.occlusion, rng);

  // Session time 0 is start_s on every clock written.
  const double start_s = synth_start_time(options);
  SessionManifest manifest = make_manifest(options, protocol, camera, start_s);
  std::unique_ptr<SessionBagWriter> bag;
  if (options.format == "bag") {
    bag = std::make_unique<SessionBagWriter>(out.path("session.bag").string(),
                                             bag_settings(options, start_s),
                                             camera, frame_t);
  } else {
    write_camera_model(out.path("camera.yaml").string(), camera,
                       options.camera_form == "ros" ? CameraFileForm::kRos
                                                    : CameraFileForm::kOpenCv);
  }
  const bool has_spring = !protocol.spring_finger.empty();
  const std::vector<PushCommand> pushes = push_commands(timeline, has_spring);
  if (manifest.pushes_topic) {
    for (const PushCommand& p : pushes) bag->add_push(p);
  } else {
    out.write_text("pushes.csv", push_log(pushes, has_spring, start_s));
  }
  std::map<std::string, std::vector<double>> clean =
      clean_pdc(timeline, biotac_t);
  write_biotac_log(options, start_s, biotac_t, clean, manifest, out, bag.get(),
                   rng);
  write_session_manifest(out.path("session.yaml").string(), manifest);

  // The video: every frame rendered from the noise-free pose.
  const FramePoses poses = frame_poses(timeline, frame_t);
  const SceneConstants constants = draw_scene_constants(options, camera, rng);
  const SceneMaker make_scene(options, protocol, timeline, camera, frame_t,
                              poses, events, constants);
  VideoOutput video(options, manifest.video.file, out, bag.get());
  const FrameVisibility visibility =
      render_video(options, camera, make_scene, constants.noise_seed,
                   static_cast<long>(frame_t.size()), video);
  video.close();
  std::vector<double> written_t = frame_t;
  for (double& t : written_t) t += start_s;
  if (options.irregular_timestamps && !bag) write_timestamps(written_t, out);

  out.write_text("truth/poses.csv", truth_poses(written_t, poses));
  out.write_text("truth/frames.csv", truth_frames(written_t, visibility));
  TruthSignals signals;
  signals.biotac_t = biotac_t;
  signals.push_pdc = clean[protocol.push_finger];
  signals.frame_t = frame_t;
  signals.frame_rotation = poses.rotation;
  signals.frame_position_m = poses.position;
  out.write_text("truth/pushes.csv",
                 truth_pushes(timeline, manifest, signals, has_spring));
  out.write_text("truth/disturbances.csv",
                 truth_disturbances(timeline, start_s));
}

}  // namespace pushlab
