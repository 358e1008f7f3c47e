#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "pushlab/features/finger_features.h"
#include "pushlab/haptic/haptic_features.h"
#include "pushlab/io/push_log.h"
#include "pushlab/io/session.h"
#include "pushlab/io/session_manifest.h"
#include "pushlab/track/track.h"

namespace pushlab {

struct FeatureOptions {
  HapticOptions haptic;
  // Reference pose: frames in [t0 - reference_lead_s, t0].
  double reference_lead_s = 0.5;
  // Below this fraction of tracked frames the visual features are missing.
  double min_tracked_frac = 0.5;
  // slip: pk4 above this (counts); unset: 3 x the session's median |pk4|.
  std::optional<double> slip_pk4;
  double slip_pk4_factor = 3.0;
  // slip: the pose this long after the window end (or just before the next
  // push, if that comes first) is not back within return_tolerance_deg.
  double return_delay_s = 1.0;
  double return_tolerance_deg = 1.0;
};

// The visual features of one push (docs/methods.md section 1, "Visual
// features").
struct VisualFeatures {
  std::optional<double> tracked_frac;  // tracked / frames in the window
  bool visual_ok = false;
  // Everything below is set only when visual_ok.
  Eigen::Matrix3d r_ref = Eigen::Matrix3d::Identity();  // object in camera
  Eigen::Vector3d p_ref = Eigen::Vector3d::Zero();      // metres
  std::optional<double> t_star;  // session clock of the maximum rotation
  std::optional<Eigen::Vector3d> rotation_vector;  // V_r, rad, object frame
  std::optional<double> rot_deg, delta_deg;
  std::optional<double> yaw_deg, pitch_deg, roll_deg;  // of R(t*)
  std::optional<double> trans_mm;
  // Angle of R_ref^T R at the return instant (for slip), degrees.
  std::optional<double> return_deg;
  // Standard deviations, first order from the frames' pose sd (docs/
  // methods.md section 1, "Uncertainty"); missing with their feature, and
  // trans_sd_mm where a frame's position sd is unknown.
  std::optional<Eigen::Vector3d> rotation_vector_sd;  // rad
  std::optional<double> rot_sd_deg, delta_sd_deg, trans_sd_mm;
};

// A push's reference pose R_ref, p_ref (docs/methods.md section 1): the
// chordal mean of the tracked frames in [t0 - lead_s, t0], else the first
// tracked frame in window_s; missing when neither has one.
struct ReferencePose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // object in camera
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  std::vector<size_t> frames;  // the track's frames averaged
};
std::optional<ReferencePose> reference_pose(
    const Track& track, double t0, const SessionManifest::Timing& timing,
    double lead_s);

// V_r and the rest from the (already smoothed) track, for a push starting at
// t0. R_ref is the chordal mean of the tracked frames in [t0 - 0.5, t0], else
// the first tracked frame in the window. t* maximises
// sum_i (sd_min / sd_i)^2 v_i(t)^2, the rotation with each component scaled
// by its measurement precision (sd_i: the window's median rotation_sd_rad of
// axis i, sd_min the smallest of the three), which is argmax |v(t)| when the
// three are equal. The window must lie inside the video (to one frame
// interval) and be tracked in at least min_tracked_frac of its frames.
// `t_return_limit` (the next push's start) bounds the slip return instant.
VisualFeatures compute_visual_features(
    const Track& track, double t0, const SessionManifest::Timing& timing,
    const Eigen::Vector3d& expected_axis, const FeatureOptions& options = {},
    std::optional<double> t_return_limit = std::nullopt);

// Everything pushes.csv says about one push.
struct PushFeatures {
  PushCommand push;
  HapticFeatures haptic;
  VisualFeatures visual;
  // 1: pk4 > slip_pk4 or the pose did not return; missing when neither
  // criterion could say yes and one could not be evaluated.
  std::optional<bool> slip;
  // Every finger of the log, th ff mf rf lf (fingers.csv).
  std::vector<FingerFeatures> fingers;
  // Why features are missing (missing_reason.h); empty when none is.
  std::string reason;
};

struct SessionFeatures {
  std::string session;  // manifest name
  std::vector<std::string> carried_columns;
  std::optional<std::string> spring_finger;  // its pdc_peak is spring_pdc
  std::optional<double> slip_pk4;            // the threshold used
  std::vector<PushFeatures> pushes;          // in push-log order
};

// Features of every push of the session. A push whose window is partly
// outside the recording or has gaps gets its flags and missing values; the
// other pushes are unaffected.
SessionFeatures compute_session_features(const SessionManifest& manifest,
                                         const BiotacLog& biotac,
                                         const PushLog& pushes,
                                         const Track& track,
                                         const FeatureOptions& options = {});
inline SessionFeatures compute_session_features(
    const Session& session, const Track& track,
    const FeatureOptions& options = {}) {
  return compute_session_features(session.manifest, session.biotac,
                                  session.pushes, track, options);
}

// The fingers.csv row of `finger` for this push, or null.
const FingerFeatures* find_finger(const PushFeatures& push,
                                  const std::string& finger);

// pushes.csv: the columns of push_table_columns(), spring_pdc when the
// session has a spring finger, then the push log's
// repeat, label and (when any push has it) spring_disp_mm, then its other
// carried columns in their order (the layout of `synth --table-only`).
std::string push_table_csv(const SessionFeatures& features);
// track.csv: frame,t,detected,rx,ry,rz,tx,ty,tz,reproj_px,margin, then the
// pose sd rx_sd,ry_sd,rz_sd (object axes, rad), tx_sd,ty_sd,tz_sd (camera
// axes, m), with empty fields where the tag was not found (and a position sd
// where it was not estimated).
std::string track_table_csv(const Track& track);

}  // namespace pushlab
