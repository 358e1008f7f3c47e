#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace pushlab {

// How temporal_smoothing.h made a frame's pose: smoothed frames of one
// segment share measurements, so their errors are correlated.
struct SmoothingKernel {
  long segment = -1;  // -1: not smoothed
  double half_window_s = 0;
  double frame_interval_s = 0;  // the segment's median
  int degree = 0;
  // Correlation of the measurement errors of frames within this frame's
  // window, per coordinate (rotation x y z, position x y z), from the
  // scatter calibration (docs/methods.md section 1): 0 for independent
  // errors, 1 for wholly shared ones.
  Eigen::Matrix<double, 6, 1> shared = Eigen::Matrix<double, 6, 1>::Zero();
};

// One video frame of the re-tracked object (track.csv row).
struct TrackedFrame {
  long frame = 0;
  double t = 0;  // session clock
  bool detected = false;
  // Object frame in the camera frame (tag frame shifted by object_offset_m).
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double reproj_px = 0;  // RMS reprojection error of the final pose
  double margin = 0;     // libapriltag decision margin
  // Measurement standard deviation of the rotation, per axis of the object
  // frame (rad): the tilt axes are far noisier than the viewing axis.
  Eigen::Vector3d rotation_sd_rad = Eigen::Vector3d::Constant(1e-3);
  // Of the position, per camera axis (m); zero when not estimated.
  Eigen::Vector3d position_sd_m = Eigen::Vector3d::Zero();
  SmoothingKernel smoothing;
  // Decoded from a frame the video codec predicted from others (P/B).
  bool inter_coded = false;
};

struct Track {
  std::vector<TrackedFrame> frames;
  long frames_read = 0;
  long frames_expected = 0;  // from the container, 0 if unknown
  bool broke_off = false;    // decoding stopped before the announced end
  // Frames of the recording before the last one read that never decoded
  // (VideoSource::gaps); frames holds only those read.
  long frames_lost = 0;
  std::vector<int> other_ids_seen;  // tags seen that are not the object
  long rejected = 0;  // object-id detections rejected (margin or jump)
  // tag.bundle: tags left out of a frame's fused pose as outliers.
  long bundle_tags_dropped = 0;
  // Frames moved to the principal row's time (camera line_delay_s).
  long rolling_shutter_frames = 0;
  // The session's median of the refinement's sandwich inflation (the
  // refined frames' covariance is it times their model covariance); 0
  // when no frame was refined.
  double refinement_inflation = 0;
  // CPU time of re-tracking's stages, summed over threads (s): decoding
  // (the thread that reads; libav's own threads, used from 4 jobs on, are
  // not counted), detection (libapriltag and the planar poses) and the
  // photometric refinement. Not deterministic: for logs and benchmarks.
  double cpu_decode_s = 0, cpu_detection_s = 0, cpu_refinement_s = 0;
  // Photometric refinements run; of them, ended outside their start's
  // neighbourhood and discarded (refinement_neighbourhood); of those,
  // stopped after their first round (PhotometricOptions::stop_outside_start).
  long refinements = 0, refinements_left_start = 0, refinements_stopped = 0;
  // The error inter-frame video coding adds to a pose (sd per rotation axis,
  // rad, then per position axis, m; coding_error.h), included in every sd.
  // Zero for intra-only video; NaN when the video is inter-coded but has too
  // few intra frames among the tracked ones to tell (a warning says so).
  Eigen::Matrix<double, 6, 1> coding_sd = Eigen::Matrix<double, 6, 1>::Zero();
  long coding_intra_frames = 0;       // intra frames the estimate rests on
  std::vector<std::string> warnings;  // e.g. "video.mp4: decoding stopped..."
};

}  // namespace pushlab
