pushlab_test(track_test track_test.cc)
