# Depends on lib/track only through track.h (the Track data type); the
# tracker itself (pushlab_track) is not linked.
pushlab_library(features
  disturbance_segments.cc
  disturbances.cc
  finger_features.cc
  finger_tables.cc
  missing_reason.cc
  pdc_envelope.cc
  pdc_grid_sampler.cc
  pose_uncertainty.cc
  push_features.cc
  push_series.cc
  rotation.cc
)
target_link_libraries(pushlab_features
  PUBLIC pushlab_io pushlab_haptic pushlab_stats pushlab_track Eigen3::Eigen
  PRIVATE fmt::fmt)
