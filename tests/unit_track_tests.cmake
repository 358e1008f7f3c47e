# Direct unit tests of single library files, each against values known
# independently of the code under test.
pushlab_test(photometric_refinement_test photometric_refinement_test.cc)
pushlab_test(pixel_budget_test pixel_budget_test.cc)
pushlab_test(rolling_shutter_test rolling_shutter_test.cc)
pushlab_test(rolling_shutter_track_test rolling_shutter_track_test.cc)
pushlab_test(provenance_test provenance_test.cc)
target_compile_definitions(provenance_test PRIVATE
  PUSHLAB_TEST_VERSION="${PROJECT_VERSION}"
  PUSHLAB_TEST_GIT_REVISION="${PUSHLAB_GIT_REVISION}")
pushlab_test(bundle_pose_test bundle_pose_test.cc)
# Bundles on real frames: accuracy figures like real_images_test, the
# Release pass only (the fusion runs under the sanitizers in
# bundle_pose_test and bundle_sessions_test).
pushlab_test(real_bundle_test real_bundle_test.cc LABEL slow)
target_link_libraries(real_bundle_test PRIVATE nlohmann_json::nlohmann_json)
pushlab_test(ordered_pipeline_test ordered_pipeline_test.cc)
