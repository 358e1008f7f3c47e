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

#include "pushlab/io/session.h"
#include "pushlab/track/tag_pose.h"
#include "pushlab/track/tracker.h"

namespace pushlab::test {

// The ViSP camera file of visp-rbt-a (no distortion).
inline CameraModel visp_camera(const std::filesystem::path& cam_json) {
  std::ifstream in(cam_json);
  const nlohmann::json j = nlohmann::json::parse(in);
  CameraModel camera;
  camera.width = j.at("w").get<int>();
  camera.height = j.at("h").get<int>();
  camera.camera_matrix =
      cv::Matx33d(j.at("px").get<double>(), 0, j.at("u0").get<double>(), 0,
                  j.at("py").get<double>(), j.at("v0").get<double>(), 0, 0, 1);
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

struct PoseSeries {
  // Per frame index: detected, rotation, translation, sd.
  std::vector<TrackedFrame> frames;
};

inline double percentile(std::vector<double> values, double p) {
  if (values.empty()) return NAN;
  std::sort(values.begin(), values.end());
  const double pos = p * (values.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(values.size() - 1, lo + 1);
  return values[lo] + (pos - lo) * (values[hi] - values[lo]);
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

// Rotation mean by iterated tangent-space median-free averaging: the chordal
// mean, then the mean of the log residuals until it settles.
inline Eigen::Matrix3d mean_rotation(const std::vector<Eigen::Matrix3d>& rs) {
  Eigen::Matrix3d m = rs.front();
  for (int it = 0; it < 20; ++it) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const Eigen::Matrix3d& r : rs) {
      const Eigen::AngleAxisd aa(m.transpose() * r);
      sum += aa.angle() * aa.axis();
    }
    const Eigen::Vector3d step = sum / static_cast<double>(rs.size());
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
    const Eigen::Vector3d et = trans[k] - tmean;
    const Eigen::Vector3d sa = fa.position_sd_m, sb = fb.position_sd_m;
    for (int axis = 0; axis < 3; ++axis) {
      const double s = std::hypot(sa(axis), sb(axis));
      if (s > 0) out.z_translation.push_back(et(axis) / s);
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

// Pooled deviations of every pair of `ids`' single-tag tracks, and the best
// pair's (the lowest p95 rotation deviation).
struct SingleTagFigures {
  std::vector<double> rotation_deg, translation_mm;  // pooled
  PairDeviations best;
};

inline SingleTagFigures single_tag_figures(const std::map<int, Track>& tracks,
                                           const std::vector<int>& ids) {
  SingleTagFigures out;
  double best = INFINITY;
  for (size_t i = 0; i < ids.size(); ++i) {
    for (size_t j = i + 1; j < ids.size(); ++j) {
      PairDeviations d = pair_deviations(
          tracks.at(ids[i]).frames, tracks.at(ids[j]).frames, ids[i], ids[j]);
      out.rotation_deg.insert(out.rotation_deg.end(), d.rotation_deg.begin(),
                              d.rotation_deg.end());
      out.translation_mm.insert(out.translation_mm.end(),
                                d.translation_mm.begin(),
                                d.translation_mm.end());
      const double p95 = percentile(d.rotation_deg, 0.95);
      if (p95 < best) best = p95, out.best = std::move(d);
    }
  }
  return out;
}

// visp-rbt-a's board: every tag tracked alone (7 and 11 are never seen
// whole) and the layout calibrated from those tracks in tag 0's frame.
struct VispBoard {
  std::filesystem::path dir;
  CameraModel camera;
  std::map<int, Track> singles;
  std::vector<SessionManifest::BundleTag> layout;
  static constexpr double kSize = 0.0955;

  VispBoard(const std::filesystem::path& data, const TrackOptions& options)
      : dir(data), camera(visp_camera(data / "cam.json")) {
    for (int id = 0; id < 12; ++id) {
      if (id == 7 || id == 11) continue;
      singles[id] = track_video(
          image_session(dir / "frames", camera, 30, "tag36h11", id, kSize),
          options);
    }
    layout = calibrate_layout(singles, 0, kSize);
  }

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
