# lib/models, the regression parts of lib/stats and pushlab fit (issue 5).
pushlab_test(models_test models_test.cc)
target_link_libraries(models_test PRIVATE pushlab_models pushlab_stats)
pushlab_test(fit_command_test fit_command_test.cc
  SLOW "FitCommand.ExtractedHybridDirectionSessionRecoversTheDirectionLaw:FitCommand.ExtractedMultiDistanceSessionRecoversTheSlopes")
pushlab_test(model_command_test model_command_test.cc)
