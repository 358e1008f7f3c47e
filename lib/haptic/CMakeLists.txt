pushlab_library(haptic
  haptic_features.cc
)
target_link_libraries(pushlab_haptic PUBLIC pushlab_io)
