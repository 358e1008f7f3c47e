# tests of the tag codes (lib/tag) and of the tracker's tag detector and
# pose (lib/track/tag_detector, lib/track/tag_pose)
pushlab_test(tag_code_test tag_code_test.cc)
target_link_libraries(tag_code_test PRIVATE pushlab_tag)
pushlab_test(tag_detector_test tag_detector_test.cc)
pushlab_test(tag_pose_test tag_pose_test.cc)
