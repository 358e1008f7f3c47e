pushlab_library(tag
  tag_code.cc
  tag_family.cc
)
target_link_libraries(pushlab_tag PRIVATE apriltag::apriltag)
