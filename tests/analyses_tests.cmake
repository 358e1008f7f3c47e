# pushlab repeatability and robustness (issue 16): the statistics and the
# disturbance detector on hand-made tables and signals, the commands on
# hand-made extract directories, and both on generated sessions.
pushlab_test(repeatability_test repeatability_test.cc)
target_link_libraries(repeatability_test PRIVATE pushlab_stats)
pushlab_test(disturbances_test disturbances_test.cc)
# Whole generated sessions through extract: Release only (every extract under
# the sanitizers already computes the series and signals these read).
pushlab_test(analyses_sessions_test analyses_sessions_test.cc LABEL slow)
