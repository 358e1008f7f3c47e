pushlab_test(tracker_test tracker_test.cc LABEL sessions SLOW "Track.AccuracyAgainstTruth")
pushlab_test(excursions_test excursions_test.cc)
