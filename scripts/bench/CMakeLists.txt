# Baselines that scripts/bench-* compare pushlab against.
add_executable(naive_track naive_track.cc)
target_link_libraries(naive_track PRIVATE ${OpenCV_LIBS} apriltag::apriltag)
pushlab_target_options(naive_track LIB)
