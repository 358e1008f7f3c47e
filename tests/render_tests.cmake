# tests of the tag renderer (lib/synth/tag_renderer)
pushlab_test(tag_renderer_test tag_renderer_test.cc
  SESSIONS "TagRenderer.AprilTagCornersMatchTruthWith*")
target_link_libraries(tag_renderer_test PRIVATE TBB::tbb)

# Not a test: frames per second of TagRenderer (scripts/bench-synth-render).
add_executable(render_bench render_bench.cc)
target_link_libraries(render_bench PRIVATE pushlab_synth TBB::tbb opencv_core)
pushlab_target_options(render_bench GLUE)
