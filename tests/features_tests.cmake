pushlab_test(haptic_features_test haptic_features_test.cc)
pushlab_test(finger_features_test finger_features_test.cc)
# Whole generated sessions through extract and fit: Release only (every
# extract under the sanitizers already computes the per-finger features).
pushlab_test(finger_sessions_test finger_sessions_test.cc LABEL slow)
pushlab_test(push_features_test push_features_test.cc SESSIONS "SessionFeatures.*")
pushlab_test(extract_test extract_test.cc LABEL sessions)
# The accuracy sweep over every experiment type; the image-directory session
# of the enhanced experiment stays in the sessions tier.
pushlab_test(check_sessions_test check_sessions_test.cc
  SESSIONS "Sessions/ExtractEveryExperiment.*/enhanced"
  SLOW "Sessions/ExtractEveryExperiment.*-Sessions/ExtractEveryExperiment.*/enhanced")
# A generated session moved to an epoch clock (ROS times) against itself.
pushlab_test(epoch_clock_test epoch_clock_test.cc LABEL sessions)
