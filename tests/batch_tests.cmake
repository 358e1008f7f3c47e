# pushlab batch and pushlab merge (issue 6).
pushlab_test(batch_test batch_test.cc LABEL sessions
  UNIT "Batch.UsageErrorsExitTwoAndShardsSplitTheSortedSessions"
  # They re-extract whole sessions in child processes; the batch process's
  # own paths run in the other Batch tests.
  SLOW "Batch.RerunRecomputesNothingUntilAnInputChangesOrForce:Batch.SecondRunIntoTheReportIsRefusedAndAKilledRunResumes:Batch.ThreeShardsMergeToTheSummaryOfOneRun:Batch.SessionAxisReachesTheRewardMap:Batch.GroupsPairEnhancedWithVirtualFrameSessions")
