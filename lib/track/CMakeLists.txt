pushlab_library(track
  bundle_detection.cc
  bundle_frame.cc
  bundle_pose.cc
  coding_error.cc
  excursions.cc
  normal_cdf.cc
  photometric_model.cc
  photometric_refinement.cc
  photometric_scan.cc
  pixel_budget.cc
  rolling_shutter.cc
  so3.cc
  tag_detector.cc
  tag_candidates.cc
  tag_family.cc
  tag_pose.cc
  temporal_smoothing.cc
  tracker.cc
)
target_link_libraries(pushlab_track
  PUBLIC pushlab_io pushlab_stats pushlab_tag Eigen3::Eigen opencv_core
  PRIVATE apriltag::apriltag opencv_imgproc opencv_calib3d Ceres::ceres)
