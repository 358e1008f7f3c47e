pushlab_test(haptic_test haptic_test.cc)
pushlab_test(features_test features_test.cc)
pushlab_test(extract_test extract_test.cc)
pushlab_test(check_sessions_test check_sessions_test.cc)
