# tests of the tag renderer (lib/synth/tag_renderer)
# The two corner sweeps run the same renderer code (the pinhole one with a
# zero distortion model), and its pose check is AprilTagPoseGivesTruthFrame's:
# the sanitizers run one of them.
pushlab_test(tag_renderer_test tag_renderer_test.cc
  SESSIONS "TagRenderer.AprilTagCornersMatchTruthWithDistortion"
  SLOW "TagRenderer.AprilTagCornersMatchTruthWithoutDistortion")
target_link_libraries(tag_renderer_test PRIVATE TBB::tbb)

# Not a test: frames per second of TagRenderer (scripts/bench-synth-render).
add_executable(render_bench render_bench.cc)
target_link_libraries(render_bench PRIVATE pushlab_synth TBB::tbb opencv_core)
pushlab_target_options(render_bench GLUE)
