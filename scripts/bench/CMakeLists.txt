# Baselines that scripts/bench-* compare pushlab against.
add_executable(naive_track naive_track.cc)
target_link_libraries(naive_track PRIVATE ${OpenCV_LIBS} apriltag::apriltag)
pushlab_target_options(naive_track LIB)
add_executable(start_dependence start_dependence.cc)
target_link_libraries(start_dependence PRIVATE pushlab_track pushlab_io fmt::fmt)
pushlab_target_options(start_dependence LIB)
