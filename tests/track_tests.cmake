pushlab_test(track_test track_test.cc LABEL sessions SLOW "Track.AccuracyAgainstTruth")
pushlab_test(track_excursion_test track_excursion_test.cc)
