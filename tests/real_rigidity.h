#pragma once

// Per-frame pose precision on real images without ground truth: tags on one
// rigid board keep their relative pose, so the spread of that relative pose
// over the frames is the precision (issue 18). Shared by real_images_test
// and real_bench (scripts/bench-real).

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "percentile.h"
#include "pushlab/io/session.h"
#include "pushlab/track/tag_pose.h"
#include "pushlab/track/tracker.h"

namespace pushlab::test {

// The ViSP camera file of visp-rbt-a (no distortion). Its RealSense colour
// sensor has a rolling shutter of unknown line delay: taken as a sensor that
// reads its rows evenly over the frame period, 1 / (30 fps x 480 rows), not
// fitted to the sequence (scripts/bench-real sweeps it); global_shutter
// leaves it out.
inline CameraModel visp_camera(const std::filesystem::path& cam_json,
                               bool global_shutter = false) {
  std::ifstream in(cam_json);
  const nlohmann::json j = nlohmann::json::parse(in);
  CameraModel camera;
  camera.width = j.at("w").get<int>();
  camera.height = j.at("h").get<int>();
  camera.camera_matrix =
      cv::Matx33d(j.at("px").get<double>(), 0, j.at("u0").get<double>(), 0,
                  j.at("py").get<double>(), j.at("v0").get<double>(), 0, 0, 1);
  if (!global_shutter) camera.line_delay_s = 1 / (30.0 * camera.height);
  return camera;
}

// A session holding only what track_video reads: an image directory, the
// calibration and one tag.
inline Session image_session(const std::filesystem::path& frames,
                             const CameraModel& camera, double fps,
                             const std::string& family, int id, double size_m) {
  Session session;
  session.dir = frames.parent_path().string();
  session.manifest.video.file = frames.filename().string();
  session.manifest.video.fps = fps;
  session.manifest.tag.family = family;
  session.manifest.tag.id = id;
  session.manifest.tag.size_m = size_m;
  session.camera = camera;
  return session;
}

// Deviations of one pair's relative pose from its robust mean, and their
// z-scores against the two frames' reported uncertainties.
struct PairDeviations {
  int a = 0, b = 0;
  std::vector<size_t> frame;         // index into the tracks, per deviation
  std::vector<double> rotation_deg;  // angle from the mean relative rotation
  std::vector<double> translation_mm;
  std::vector<double> z;              // per axis of the relative rotation error
  std::vector<double> z_translation;  // per axis of the translation error
};

// The Karcher mean of the rotations (the mean of the log residuals is zero
// at it), or with `median` their geodesic median (Weiszfeld: residuals
// weighted by 1 / angle), which a few blurred frames do not pull.
inline Eigen::Matrix3d mean_rotation(const std::vector<Eigen::Matrix3d>& rs,
                                     bool median = false) {
  Eigen::Matrix3d m = rs.front();
  for (int it = 0; it < (median ? 200 : 20); ++it) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double weights = 0;
    for (const Eigen::Matrix3d& r : rs) {
      const Eigen::AngleAxisd aa(m.transpose() * r);
      const double w = median ? 1 / std::max(aa.angle(), 1e-9) : 1;
      sum += w * aa.angle() * aa.axis();
      weights += w;
    }
    const Eigen::Vector3d step = sum / weights;
    if (step.norm() < 1e-12) break;
    m = m *
        Eigen::AngleAxisd(step.norm(), step.normalized()).toRotationMatrix();
  }
  return m;
}

inline PairDeviations pair_deviations(const std::vector<TrackedFrame>& ta,
                                      const std::vector<TrackedFrame>& tb,
                                      int a, int b) {
  PairDeviations out;
  out.a = a, out.b = b;
  std::vector<Eigen::Matrix3d> rel;
  std::vector<Eigen::Vector3d> trans;
  std::vector<size_t> index;
  const size_t n = std::min(ta.size(), tb.size());
  for (size_t i = 0; i < n; ++i) {
    if (!ta[i].detected || !tb[i].detected) continue;
    rel.push_back(ta[i].rotation.transpose() * tb[i].rotation);
    trans.push_back(ta[i].rotation.transpose() *
                    (tb[i].position_m - ta[i].position_m));
    index.push_back(i);
  }
  if (rel.size() < 3) return out;
  const Eigen::Matrix3d mean = mean_rotation(rel);
  Eigen::Vector3d tmean = Eigen::Vector3d::Zero();
  for (const auto& t : trans) tmean += t;
  tmean /= static_cast<double>(trans.size());
  for (size_t k = 0; k < rel.size(); ++k) {
    const Eigen::AngleAxisd aa(mean.transpose() * rel[k]);
    out.frame.push_back(index[k]);
    out.rotation_deg.push_back(aa.angle() * 180 / M_PI);
    out.translation_mm.push_back((trans[k] - tmean).norm() * 1e3);
    // The error of R_a^T R_b in b's frame: a's rotation error, carried into
    // b's frame, and b's own (independent, per-axis sd in each tag's frame).
    const TrackedFrame& fa = ta[index[k]];
    const TrackedFrame& fb = tb[index[k]];
    const Eigen::Vector3d e = aa.angle() * aa.axis();
    const Eigen::Matrix3d rab = rel[k];  // b's axes in a's frame
    Eigen::Matrix3d cov =
        Eigen::Matrix3d(fb.rotation_sd_rad.cwiseAbs2().asDiagonal());
    cov += rab.transpose() *
           Eigen::Matrix3d(fa.rotation_sd_rad.cwiseAbs2().asDiagonal()) * rab;
    for (int axis = 0; axis < 3; ++axis) {
      out.z.push_back(e(axis) / std::sqrt(cov(axis, axis)));
    }
    // R_a^T (t_b - t_a): both positions' errors, and a's rotation error
    // turning the baseline (d = -[rel]x omega_a, omega_a in a's frame).
    const Eigen::Vector3d et = trans[k] - tmean;
    const Eigen::Vector3d& rel_t = trans[k];
    Eigen::Matrix3d skew;
    skew << 0, -rel_t.z(), rel_t.y(), rel_t.z(), 0, -rel_t.x(), -rel_t.y(),
        rel_t.x(), 0;
    const Eigen::Matrix3d ra = fa.rotation;
    Eigen::Matrix3d tcov = ra.transpose() *
                           Eigen::Matrix3d((fa.position_sd_m.cwiseAbs2() +
                                            fb.position_sd_m.cwiseAbs2())
                                               .asDiagonal()) *
                           ra;
    tcov += skew *
            Eigen::Matrix3d(fa.rotation_sd_rad.cwiseAbs2().asDiagonal()) *
            skew.transpose();
    for (int axis = 0; axis < 3; ++axis) {
      if (tcov(axis, axis) > 0) {
        out.z_translation.push_back(et(axis) / std::sqrt(tcov(axis, axis)));
      }
    }
  }
  return out;
}

inline double sd_of(const std::vector<double>& v) {
  if (v.size() < 2) return NAN;
  double m = 0;
  for (double x : v) m += x;
  m /= v.size();
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / (v.size() - 1));
}

// The tracks of the board's tags, one session per tag id.
using BoardTracks = std::map<int, Track>;

inline BoardTracks track_board(const std::filesystem::path& dir,
                               const std::vector<int>& ids,
                               const TrackOptions& options,
                               bool global_shutter = false) {
  const CameraModel camera = visp_camera(dir / "cam.json", global_shutter);
  BoardTracks tracks;
  for (int id : ids) {
    tracks[id] = track_video(
        image_session(dir / "frames", camera, 30, "tag36h11", id, 0.0955),
        options);
  }
  return tracks;
}

// Every pair's deviations and the pooled figures.
struct RigidityStats {
  std::vector<PairDeviations> pairs;
  long detected = 0, frames = 0;
  double rotation_p50_deg = NAN, rotation_p95_deg = NAN;
  double translation_p50_mm = NAN, translation_p95_mm = NAN;
  double z_rotation_sd = NAN, z_translation_sd = NAN;
};

inline RigidityStats board_rigidity(const BoardTracks& tracks,
                                    const std::vector<int>& ids) {
  RigidityStats s;
  std::vector<double> rot, tr, z, zt;
  for (size_t i = 0; i < ids.size(); ++i) {
    for (size_t j = i + 1; j < ids.size(); ++j) {
      PairDeviations d = pair_deviations(
          tracks.at(ids[i]).frames, tracks.at(ids[j]).frames, ids[i], ids[j]);
      rot.insert(rot.end(), d.rotation_deg.begin(), d.rotation_deg.end());
      tr.insert(tr.end(), d.translation_mm.begin(), d.translation_mm.end());
      z.insert(z.end(), d.z.begin(), d.z.end());
      zt.insert(zt.end(), d.z_translation.begin(), d.z_translation.end());
      s.pairs.push_back(std::move(d));
    }
  }
  for (int id : ids) {
    for (const TrackedFrame& f : tracks.at(id).frames) {
      ++s.frames;
      s.detected += f.detected;
    }
  }
  s.rotation_p50_deg = percentile(rot, 0.5);
  s.rotation_p95_deg = percentile(rot, 0.95);
  s.translation_p50_mm = percentile(tr, 0.5);
  s.translation_p95_mm = percentile(tr, 0.95);
  s.z_rotation_sd = sd_of(z);
  s.z_translation_sd = sd_of(zt);
  return s;
}

// The layout of a board's tags in the frame of tag `origin`, calibrated from
// single-tag tracks as apriltag_ros's bundle calibration does: per tag, the
// median of its position relative to the origin tag over the frames both are
// seen in, and the mean of its relative rotation after dropping those over 3
// median deviations from a first mean.
inline std::vector<SessionManifest::BundleTag> calibrate_layout(
    const std::map<int, Track>& tracks, int origin, double size_m) {
  std::vector<SessionManifest::BundleTag> layout;
  const std::vector<TrackedFrame>& o = tracks.at(origin).frames;
  for (const auto& [id, track] : tracks) {
    std::vector<Eigen::Matrix3d> rel;
    std::array<std::vector<double>, 3> position;
    for (size_t i = 0; i < std::min(o.size(), track.frames.size()); ++i) {
      const TrackedFrame& k = track.frames[i];
      if (!o[i].detected || !k.detected) continue;
      rel.push_back(o[i].rotation.transpose() * k.rotation);
      const Eigen::Vector3d p =
          o[i].rotation.transpose() * (k.position_m - o[i].position_m);
      for (int a = 0; a < 3; ++a) position[a].push_back(p(a));
    }
    if (rel.empty()) continue;
    const Eigen::Matrix3d first = mean_rotation(rel);
    std::vector<double> angles;
    for (const auto& r : rel) angles.push_back(rotation_angle(first, r));
    const double limit = 3 * percentile(angles, 0.5);
    std::vector<Eigen::Matrix3d> kept;
    for (size_t i = 0; i < rel.size(); ++i) {
      if (angles[i] <= limit) kept.push_back(rel[i]);
    }
    const Eigen::Quaterniond q(mean_rotation(kept));
    SessionManifest::BundleTag tag;
    tag.id = id;
    tag.size_m = size_m;
    for (int a = 0; a < 3; ++a)
      tag.position_m[a] = percentile(position[a], 0.5);
    tag.quaternion = {q.w(), q.x(), q.y(), q.z()};
    layout.push_back(tag);
  }
  return layout;
}

// The tags of `ids` out of a calibrated layout.
inline std::vector<SessionManifest::BundleTag> layout_of(
    const std::vector<SessionManifest::BundleTag>& layout,
    const std::vector<int>& ids) {
  std::vector<SessionManifest::BundleTag> out;
  for (const auto& tag : layout) {
    if (std::find(ids.begin(), ids.end(), tag.id) != ids.end()) {
      out.push_back(tag);
    }
  }
  return out;
}

// image_session for a bundle of tags instead of one.
inline Session bundle_session(
    const std::filesystem::path& frames, const CameraModel& camera, double fps,
    const std::string& family,
    const std::vector<SessionManifest::BundleTag>& bundle) {
  Session session = image_session(frames, camera, fps, family,
                                  bundle.front().id, bundle.front().size_m);
  session.manifest.tag.bundle = bundle;
  return session;
}

// The pair of the board with the lowest p95 rotation deviation.
inline PairDeviations best_pair(const RigidityStats& stats) {
  return *std::min_element(
      stats.pairs.begin(), stats.pairs.end(),
      [](const PairDeviations& a, const PairDeviations& b) {
        return percentile(a.rotation_deg, 0.95) <
               percentile(b.rotation_deg, 0.95);
      });
}

// visp-rbt-a's board: every tag tracked alone (7 and 11 are never seen
// whole) and the layout calibrated from those tracks in tag 0's frame;
// single tags and bundles alike corrected for the rolling shutter, or with
// global_shutter neither.
struct VispBoard {
  std::filesystem::path dir;
  CameraModel camera;
  std::map<int, Track> singles;
  std::vector<SessionManifest::BundleTag> layout;
  static constexpr double kSize = 0.0955;

  VispBoard(const std::filesystem::path& data, const TrackOptions& options,
            bool global_shutter = false)
      : dir(data),
        camera(visp_camera(data / "cam.json", global_shutter)),
        singles(track_board(data, {0, 1, 2, 3, 4, 5, 6, 8, 9, 10}, options,
                            global_shutter)),
        layout(calibrate_layout(singles, 0, kSize)) {}

  // The bundle of `ids` (calibrated layout) through `frames`.
  Track track_bundle(const std::filesystem::path& frames,
                     const std::vector<int>& ids,
                     const TrackOptions& options) const {
    return track_video(
        bundle_session(frames, camera, 30, "tag36h11", layout_of(layout, ids)),
        options);
  }
};

}  // namespace pushlab::test

namespace pushlab::test {

// The dt-apriltags rotation set: one 0.065 m tag on a stand, turned by hand
// about the vertical in 10 deg steps from -70 to +70 deg (test_info.yaml),
// 1056x792 rectified images. Each image is tracked on its own.
struct RotationSetPose {
  int nominal_deg = 0;
  bool detected = false;
  TrackedFrame frame;
};

inline CameraModel rotation_set_camera() {
  CameraModel camera;
  camera.width = 1056;
  camera.height = 792;
  // rotation_test.K of test_info.yaml.
  camera.camera_matrix = cv::Matx33d(329.8729619143081, 0, 528.0, 0,
                                     332.94611303946357, 396.0, 0, 0, 1);
  return camera;
}

inline std::vector<RotationSetPose> track_rotation_set(
    const std::filesystem::path& dir, const std::filesystem::path& scratch,
    const TrackOptions& options) {
  std::vector<RotationSetPose> out;
  for (int deg = -70; deg <= 70; deg += 10) {
    const std::filesystem::path frames =
        scratch / fmt::format("rotation_{}", deg) / "frames";
    std::filesystem::create_directories(frames);
    const std::filesystem::path link = frames / "0000.png";
    if (!std::filesystem::exists(link)) {
      std::filesystem::create_symlink(
          std::filesystem::absolute(
              dir / fmt::format("test_image_rotation_{}.png", deg)),
          link);
    }
    const Session s =
        image_session(frames, rotation_set_camera(), 30, "tag36h11", 76, 0.065);
    const Track track = track_video(s, options);
    RotationSetPose pose;
    pose.nominal_deg = deg;
    pose.detected = !track.frames.empty() && track.frames[0].detected;
    if (pose.detected) pose.frame = track.frames[0];
    out.push_back(pose);
  }
  return out;
}

// Each neighbour pair's measured turn minus the nominal 10 deg, and its
// z-score against the two frames' sd about the tag's vertical (y) axis.
struct TurnErrors {
  std::vector<double> error_deg, z;
};

inline TurnErrors rotation_set_turn_errors(
    const std::vector<RotationSetPose>& poses) {
  TurnErrors out;
  for (size_t k = 1; k < poses.size(); ++k) {
    if (!poses[k - 1].detected || !poses[k].detected) continue;
    const Eigen::AngleAxisd rel(poses[k - 1].frame.rotation.transpose() *
                                poses[k].frame.rotation);
    const double turn_deg = rel.angle() * 180 / M_PI;
    out.error_deg.push_back(turn_deg - 10);
    const double sa = poses[k - 1].frame.rotation_sd_rad.y();
    const double sb = poses[k].frame.rotation_sd_rad.y();
    out.z.push_back((turn_deg - 10) * M_PI / 180 / std::hypot(sa, sb));
  }
  return out;
}

}  // namespace pushlab::test
