pushlab_test(tracker_test tracker_test.cc LABEL sessions SLOW "Track.AccuracyAgainstTruth")
pushlab_test(excursions_test excursions_test.cc)
pushlab_test(coding_error_test coding_error_test.cc)
# The tracker's sd against a rendered 30 fps session's truth: an accuracy
# figure, the Release pass only.
pushlab_test(track_uncertainty_test track_uncertainty_test.cc LABEL slow)
# Monte Carlo on generated sessions' true tracks (sessions tier).
pushlab_test(pose_uncertainty_test pose_uncertainty_test.cc SESSIONS "PoseUncertainty.*FrameErrors")

# Not a test: the tracker's precision on real images (scripts/bench-real).
add_executable(real_bench real_bench.cc)
target_link_libraries(real_bench PRIVATE ${PUSHLAB_TEST_LIBS} nlohmann_json::nlohmann_json)
target_include_directories(real_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
pushlab_target_options(real_bench GLUE)

# The tracker on real images (tests/data/real): precision, sd, frames kept.
# Accuracy figures, like the sweeps: the Release pass only (the refinement
# and the excursion rule run under the sanitizers in the other tiers).
pushlab_test(real_images_test real_images_test.cc LABEL slow)
target_link_libraries(real_images_test PRIVATE nlohmann_json::nlohmann_json opencv_imgcodecs)
# The covered tag runs the bundle's detection, fusion and outlier paths
# under the sanitizers; the accuracy against truth and the window search
# (sweeps of generated sessions) only in the Release pass.
pushlab_test(bundle_sessions_test bundle_sessions_test.cc LABEL sessions
  SLOW "BundleSessions.FusedPoseIsAtLeastAsAccurateAsOneTag:BundleSessions.WindowSearchEqualsFullFrameDetection")

# Not a test: the sd of track.csv and pushes.csv against the errors of the
# tracker on rendered sessions (docs/methods.md section 1, "Uncertainty").
add_executable(uncertainty_bench uncertainty_bench.cc)
target_link_libraries(uncertainty_bench PRIVATE ${PUSHLAB_TEST_LIBS})
target_include_directories(uncertainty_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
pushlab_target_options(uncertainty_bench GLUE)

# Not a test: how much a refined pose depends on its start (issue 21,
# scripts/bench-start; README "Speed of extract").
add_executable(start_bench start_bench.cc)
target_link_libraries(start_bench PRIVATE ${PUSHLAB_TEST_LIBS})
target_include_directories(start_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
pushlab_target_options(start_bench GLUE)

# Not a test: extract's tracking CPU with and without the refinement, the
# floor below which no refinement could bring it (issue 21,
# scripts/bench-extract; README "Speed of extract").
add_executable(tracking_floor_bench tracking_floor_bench.cc)
target_link_libraries(tracking_floor_bench PRIVATE ${PUSHLAB_TEST_LIBS})
pushlab_target_options(tracking_floor_bench GLUE)
