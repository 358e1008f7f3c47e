pushlab_test(track_test track_test.cc)
pushlab_test(track_excursion_test track_excursion_test.cc)
