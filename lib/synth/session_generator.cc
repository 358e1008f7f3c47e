#include "pushlab/synth/session_generator.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <tbb/global_control.h>
#include <tbb/parallel_pipeline.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <random>
#include <thread>

#include "pushlab/io/camera_model.h"
#include "pushlab/io/csv_writer.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/progress.h"
#include "pushlab/io/session_manifest.h"
#include "pushlab/synth/h264_writer.h"
#include "pushlab/synth/protocol.h"
#include "pushlab/synth/tag_renderer.h"
#include "pushlab/synth/timeline.h"
#include "pushlab/synth/truth_features.h"

namespace pushlab {
namespace {

constexpr double kBiotacRate = 100.0;                       // Hz
const std::array<double, 3> kObjectOffset{0.0, 0.0, 0.02};  // box centre

}  // namespace

void check_synth_options(const SynthOptions& o) {
  if (o.width < 160 || o.height < 120 || o.width > 4096 || o.height > 4096) {
    throw SettingError::of(
        "resolution",
        fmt::format("expected WxH between 160x120 and 4096x4096, got {}x{}",
                    o.width, o.height));
  }
  if (!(o.fps >= 5 && o.fps <= 240)) {
    throw SettingError::of("fps",
                           fmt::format("expected 5..240, got {}", o.fps));
  }
  if (!(o.duration_scale >= 0.1 && o.duration_scale <= 2)) {
    throw SettingError::of(
        "duration_scale",
        fmt::format("expected 0.1..2, got {}", o.duration_scale));
  }
  if (!(o.noise >= 0 && o.noise <= 10) ||
      !(o.occlusion >= 0 && o.occlusion <= 10) ||
      !(o.variation >= 0 && o.variation <= 10)) {
    throw SettingError({"noise", "occlusion", "variation"},
                       "{0}, {1} and {2}: expected 0..10");
  }
  if (o.video == "mp4" && (o.width % 2 || o.height % 2)) {
    throw SettingError::of(
        "resolution",
        fmt::format("expected an even width and height (H.264), got {}x{}",
                    o.width, o.height));
  }
  if (o.tag_id < 0 || o.tag_id > 500) {
    throw SettingError::of("tag_id",
                           fmt::format("expected 0..500, got {}", o.tag_id));
  }
}

namespace {

// The thesis's webcam: 640x480 with a ~56 deg horizontal field of view; other
// resolutions keep the same field of view along the width.
CameraModel make_camera(const SynthOptions& o, std::mt19937_64& rng) {
  CameraModel camera;
  camera.width = o.width;
  camera.height = o.height;
  const double f = 0.94 * o.width;
  camera.camera_matrix =
      cv::Matx33d(f, 0, 0.5 * o.width - 0.006 * o.width, 0, f,
                  0.5 * o.height + 0.006 * o.height, 0, 0, 1);
  bool distorted = o.distortion == "on";
  if (o.distortion == "auto") distorted = (rng() % 2) == 1;
  if (distorted) {
    camera.distortion = {-0.11, 0.06, 0.0008, -0.0005, -0.01};
  } else {
    camera.distortion = {0, 0, 0, 0, 0};
  }
  return camera;
}

std::vector<double> frame_times(const SynthOptions& o, double duration,
                                std::mt19937_64& rng) {
  std::vector<double> t;
  const double dt = 1.0 / o.fps;
  if (!o.irregular_timestamps) {
    const long n = static_cast<long>(std::floor(duration * o.fps));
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
    // Times are written to 10 us (%.9g keeps that up to 10^4 s); truth uses
    // the same rounded times.
    v = std::round(v * 1e5) / 1e5;
    if (!t.empty() && v <= t.back() + 1e-4) v = t.back() + 1e-4;
    t.push_back(v);
  }
  return t;
}

cv::Vec3d to_cv(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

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

cv::Point2d project(const CameraModel& camera, const Eigen::Vector3d& p) {
  std::vector<cv::Point3d> in{{p.x(), p.y(), p.z()}};
  std::vector<cv::Point2d> out;
  cv::projectPoints(in, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0),
                    camera.camera_matrix, camera.distortion, out);
  return out[0];
}

struct FrameJob {
  long index = 0;
  TagScene scene;
  Photometry photometry;
  RenderedFrame frame;
};

}  // namespace

Protocol synth_protocol(const SynthOptions& o) {
  check_synth_options(o);
  Protocol protocol = make_protocol(o.experiment, o.manipulation);
  truncate_protocol(protocol, o.max_pushes);
  return protocol;
}

void generate_session(const SynthOptions& o, OutputDir& out) {
  const Protocol protocol = synth_protocol(o);
  std::mt19937_64 rng(o.seed);
  const double k = o.duration_scale;
  const Timeline timeline(protocol, k, o.variation, rng);
  const CameraModel camera = make_camera(o, rng);
  const double duration = timeline.duration();
  const std::vector<double> frame_t = frame_times(o, duration, rng);
  const std::vector<double> biotac_t = biotac_times(duration, o.noise, rng);
  const auto events = occlusion_events(duration, o.occlusion, rng);
  const Eigen::Vector3d offset(kObjectOffset[0], kObjectOffset[1],
                               kObjectOffset[2]);

  // --- session.yaml and camera.yaml
  SessionManifest m;
  m.name =
      fmt::format("{}-{}-s{}", o.experiment, protocol.manipulation, o.seed);
  m.experiment = o.experiment;
  m.manipulation = protocol.manipulation;
  m.support_model = protocol.support_model;
  m.push_finger = protocol.push_finger;
  m.expected_axis = {protocol.expected_axis[0], protocol.expected_axis[1],
                     protocol.expected_axis[2]};
  m.camera = "camera.yaml";
  m.video.file = o.video == "frames" ? "frames"
                 : o.video == "avi"  ? "video.avi"
                                     : "video.mp4";
  if (o.irregular_timestamps) m.video.timestamps = "video_timestamps.csv";
  m.video.fps = o.fps;
  m.video.start_time = 0.0;
  m.tag.family = "tag36h11";
  m.tag.id = o.tag_id;
  m.tag.size_m = o.tag_size_m;
  m.tag.object_offset_m = kObjectOffset;
  m.biotac.file = "biotac.csv";
  m.biotac.clock_offset_s = o.clock_offset_s;
  m.biotac.fingers = {"ff", "mf", "rf", "lf", "th"};
  m.pushes = "pushes.csv";
  m.timing.baseline_s = {-0.3, 0.0};
  m.timing.samples_s = {0.0, 1.7 * k, 3.5 * k, 7.0 * k};
  m.timing.window_s = {0.0, 7.0 * k};
  m.notes_yaml = fmt::format(
      "generated_by: pushlab synth\nseed: {}\nduration_scale: {}\n"
      "camera_distortion: {}\n",
      o.seed, k, camera.distortion[0] != 0 ? "on" : "off");
  write_session_manifest(out.path("session.yaml").string(), m);
  write_camera_model(
      out.path("camera.yaml").string(), camera,
      o.camera_form == "ros" ? CameraFileForm::kRos : CameraFileForm::kOpenCv);

  // --- pushes.csv (the command log)
  const bool has_spring = !protocol.spring_finger.empty();
  std::vector<std::string> push_header{"push_id",   "t_start",     "theta_deg",
                                       "alpha_deg", "distance_mm", "sequence",
                                       "repeat",    "label"};
  if (has_spring) push_header.push_back("spring_disp_mm");
  CsvWriter pushes_csv(push_header);
  for (const auto& p : timeline.pushes()) {
    pushes_csv.cell(p.push_id)
        .cell(p.t_start)
        .cell(p.plan.theta_deg)
        .cell(p.plan.alpha_deg)
        .cell(p.plan.distance_mm)
        .cell(static_cast<long long>(p.plan.sequence))
        .cell(static_cast<long long>(p.plan.repeat))
        .cell(p.plan.label);
    if (has_spring) {
      pushes_csv.cell(std::round(p.outcome.spring_disp_mm * 1000) / 1000);
    }
    pushes_csv.end_row();
  }
  out.write_text("pushes.csv", pushes_csv.text());

  // --- biotac.csv: integer PDC with sensor noise, on the BioTac clock
  std::normal_distribution<double> pdc_noise(0.0, 0.6 * o.noise);
  const std::vector<std::string> fingers{"th", "ff", "mf", "rf", "lf"};
  std::map<std::string, std::vector<double>> clean;
  for (const auto& f : fingers) {
    auto& v = clean[f];
    v.reserve(biotac_t.size());
    for (double t : biotac_t) v.push_back(timeline.pdc(f, t));
  }
  if (o.biotac_form == "ros") {
    // rostopic echo -p of sr_robot_msgs/BiotacAll, the oldest layout
    // (pac0, pac1, pdc, tac, tdc, electrodes[19]), tactiles in ff mf rf lf th.
    std::vector<std::string> header{"%time", "field.header.seq",
                                    "field.header.stamp",
                                    "field.header.frame_id"};
    for (int t = 0; t < 5; ++t) {
      for (const char* s : {"pac0", "pac1", "pdc", "tac", "tdc"}) {
        header.push_back(fmt::format("field.tactiles{}.{}", t, s));
      }
      for (int e = 0; e < 19; ++e) {
        header.push_back(fmt::format("field.tactiles{}.electrodes{}", t, e));
      }
    }
    CsvWriter w(header);
    for (size_t j = 0; j < biotac_t.size(); ++j) {
      const auto ns = static_cast<long long>(
          std::llround((biotac_t[j] - o.clock_offset_s + 1.7e9) * 1e9));
      w.cell(ns).cell(static_cast<long long>(j)).cell(ns).cell("rh_palm");
      for (const auto& f : m.biotac.fingers) {
        w.cell(2048LL)
            .cell(2047LL)
            .cell(static_cast<long long>(
                std::lround(clean[f][j] + pdc_noise(rng))))
            .cell(2040LL)
            .cell(2800LL);
        for (int e = 0; e < 19; ++e)
          w.cell(static_cast<long long>(3000 + 10 * e));
      }
      w.end_row();
    }
    out.write_text("biotac.csv", w.text());
    // The ROS clock starts at an epoch: say so in the manifest.
    m.biotac.clock_offset_s = o.clock_offset_s - 1.7e9;
    write_session_manifest(out.path("session.yaml").string(), m);
  } else {
    std::vector<std::string> header{"t"};
    for (const auto& f : fingers) header.push_back(f + "_pdc");
    CsvWriter w(header);
    for (size_t j = 0; j < biotac_t.size(); ++j) {
      w.cell(biotac_t[j] - o.clock_offset_s);
      for (const auto& f : fingers) {
        // PDC is an integer count; a noise-free log stays unquantised so
        // that tests can recompute truth/ from the session's own files.
        if (o.noise > 0) {
          w.cell(static_cast<long long>(
              std::lround(clean[f][j] + pdc_noise(rng))));
        } else {
          w.cell(clean[f][j]);
        }
      }
      w.end_row();
    }
    out.write_text("biotac.csv", w.text());
  }

  // --- the video: every frame rendered from the noise-free pose
  std::vector<Eigen::Matrix3d> frame_rotation(frame_t.size());
  std::vector<Eigen::Vector3d> frame_position(frame_t.size());
  for (size_t i = 0; i < frame_t.size(); ++i) {
    timeline.object_pose(frame_t[i], frame_rotation[i], frame_position[i]);
  }
  const TagRenderer renderer(camera);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double light_phase = 2 * M_PI * uniform(rng);
  const cv::Vec2d gradient(0.12 * (uniform(rng) - 0.5),
                           0.12 * (uniform(rng) - 0.5));
  const double px = o.width / 640.0;  // finger sizes follow the resolution
  TagPlacement distractor;
  distractor.id = (o.tag_id + 5) % 500;
  distractor.size_m = 0.03;
  {
    const double z = 0.32;
    const double u = 0.13 * o.width, v = 0.80 * o.height;
    distractor.tvec = cv::Vec3d((u - camera.cx()) * z / camera.fx(),
                                (v - camera.cy()) * z / camera.fy(), z);
    distractor.rvec = cv::Vec3d(0.05, -0.08, 0.6);
  }
  const uint64_t texture_seed = rng();
  const uint64_t noise_seed = rng();

  auto make_scene = [&](long i) {
    FrameJob job;
    job.index = i;
    const double t = frame_t[i];
    const Eigen::Matrix3d& r = frame_rotation[i];
    const Eigen::Vector3d tag_centre = frame_position[i] - r * offset;
    const Eigen::AngleAxisd aa(r);
    job.scene.object_tag.family = "tag36h11";
    job.scene.object_tag.id = o.tag_id;
    job.scene.object_tag.size_m = o.tag_size_m;
    job.scene.object_tag.rvec = to_cv(aa.axis() * aa.angle());
    job.scene.object_tag.tvec = to_cv(tag_centre);
    job.scene.face.size_m = {0.14, 0.05};
    job.scene.texture_seed = texture_seed;
    if (o.distractor) job.scene.distractors.push_back(distractor);
    // Thumb on one long side of the box, index and ring on the other; the
    // push finger follows its push.
    const double progress = timeline.push_progress(t);
    auto face_point = [&](double x, double y) {
      return project(camera, tag_centre + r * Eigen::Vector3d(x, y, -0.004));
    };
    const cv::Point2d centre = face_point(0, 0);
    struct Tip {
      double x, y;
      bool pusher;
    };
    const std::vector<Tip> tips{{0.0, 0.029, protocol.push_finger == "th"},
                                {-0.035, -0.029, protocol.push_finger == "ff"},
                                {0.035, -0.029, false}};
    for (const Tip& tip : tips) {
      const double shift = tip.pusher ? 0.004 * progress : 0.0;
      const cv::Point2d a = face_point(tip.x + shift, tip.y * 1.05);
      cv::Point2d dir = a - centre;
      dir *= 1.0 / std::max(1e-9, std::hypot(dir.x, dir.y));
      CapsuleOccluder c;
      c.radius_px = 24 * px;
      c.p0 = a + dir * (c.radius_px + 2 * px);
      c.p1 = c.p0 + dir * (150 * px);
      c.albedo = 0.5;
      job.scene.capsules.push_back(c);
    }
    for (const auto& e : events) {
      if (t < e.t_begin || t > e.t_end) continue;
      const double f = std::sin(M_PI * (t - e.t_begin) / (e.t_end - e.t_begin));
      const cv::Point2d dir(std::cos(e.angle), std::sin(e.angle));
      const double half = 0.5 * o.tag_size_m * camera.fx() / tag_centre.z();
      CapsuleOccluder c;
      c.radius_px = 16 * px;
      c.p0 = centre + dir * (half * (1.0 - e.depth * f) + c.radius_px);
      c.p1 = c.p0 + dir * (200 * px);
      c.albedo = 0.45;
      job.scene.capsules.push_back(c);
    }
    job.photometry.gain =
        1.0 + 0.08 * std::sin(2 * M_PI * t / 45.0 + light_phase);
    job.photometry.gradient = gradient;
    job.photometry.blur_sigma_px = 0.6 * px;
    job.photometry.noise_sigma = 2.0 * o.noise;
    return job;
  };

  // MP4 through our own libx264 writer (deterministic), AVI as MJPG through
  // OpenCV (every frame its own JPEG), or a directory of PNG frames.
  std::unique_ptr<H264Writer> h264;
  cv::VideoWriter mjpg;
  if (o.video == "mp4") {
    h264 = std::make_unique<H264Writer>(out.path(m.video.file).string(),
                                        o.width, o.height, o.fps);
  } else if (o.video == "avi") {
    const std::string path = out.path(m.video.file).string();
    mjpg.open(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
              o.fps, cv::Size(o.width, o.height), false);
    if (!mjpg.isOpened()) {
      throw std::runtime_error(
          fmt::format("{}: cannot open the MJPG encoder", path));
    }
  } else {
    out.path("frames/.keep");
  }
  std::vector<double> occluded(frame_t.size(), 0.0);
  std::vector<char> in_view(frame_t.size(), 0);
  Progress progress_bar("synth: rendering", static_cast<long>(frame_t.size()),
                        o.progress);
  long next = 0;
  const long total = static_cast<long>(frame_t.size());
  const size_t tokens = 2 * std::max(1u, std::thread::hardware_concurrency());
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
                    renderer.render(job->scene, job->photometry, frame_rng);
                return job;
              }) &
          tbb::make_filter<std::shared_ptr<FrameJob>, void>(
              tbb::filter_mode::serial_in_order,
              [&](std::shared_ptr<FrameJob> job) {
                if (o.video == "frames") {
                  cv::imwrite(out.path(fmt::format("frames/frame_{:06}.png",
                                                   job->index))
                                  .string(),
                              job->frame.image);
                } else {
                  if (h264) {
                    h264->write(job->frame.image);
                  } else {
                    mjpg.write(job->frame.image);
                  }
                }
                occluded[job->index] = job->frame.occluded_fraction;
                in_view[job->index] = job->frame.tag_in_view;
                progress_bar.update(job->index + 1);
              }));
  progress_bar.finish();
  if (h264) h264->close();
  if (mjpg.isOpened()) mjpg.release();
  std::filesystem::remove(out.path("frames/.keep"));

  if (o.irregular_timestamps) {
    CsvWriter w({"frame", "t"});
    for (size_t i = 0; i < frame_t.size(); ++i) {
      w.cell(static_cast<long long>(i)).cell(frame_t[i]);
      w.end_row();
    }
    out.write_text("video_timestamps.csv", w.text());
  }

  // --- truth/
  {
    CsvWriter poses({"t", "rx", "ry", "rz", "tx", "ty", "tz"});
    for (size_t i = 0; i < frame_t.size(); ++i) {
      const Eigen::AngleAxisd aa(frame_rotation[i]);
      const Eigen::Vector3d v = aa.axis() * aa.angle();
      poses.cell(frame_t[i])
          .cell(v.x())
          .cell(v.y())
          .cell(v.z())
          .cell(frame_position[i].x())
          .cell(frame_position[i].y())
          .cell(frame_position[i].z());
      poses.end_row();
    }
    out.write_text("truth/poses.csv", poses.text());

    CsvWriter frames({"frame", "t", "tag_in_view", "occluded_frac"});
    for (size_t i = 0; i < frame_t.size(); ++i) {
      frames.cell(static_cast<long long>(i))
          .cell(frame_t[i])
          .cell(static_cast<long long>(in_view[i]))
          .cell(occluded[i]);
      frames.end_row();
    }
    out.write_text("truth/frames.csv", frames.text());

    TruthSignals signals;
    signals.biotac_t = biotac_t;
    signals.push_pdc = clean[protocol.push_finger];
    signals.frame_t = frame_t;
    signals.frame_rotation = frame_rotation;
    signals.frame_position_m = frame_position;
    TruthTiming timing;
    timing.baseline_s = m.timing.baseline_s;
    timing.samples_s = m.timing.samples_s;
    timing.window_s = m.timing.window_s;
    const Eigen::Vector3d axis(m.expected_axis[0], m.expected_axis[1],
                               m.expected_axis[2]);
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
    out.write_text("truth/pushes.csv", truth.text());
  }
}

}  // namespace pushlab
