# pushlab batch and pushlab merge (issue 6).
pushlab_test(batch_test batch_test.cc LABEL sessions
  UNIT "Batch.UsageErrorsExitTwoAndShardsSplitTheSortedSessions"
  # They re-extract whole sessions in child processes; the batch process's
  # own paths run in the other Batch tests (a small archive's good and
  # broken sessions, the usage errors). The page check's own work is
  # Chromium's: under the sanitizers it only held a second slot waiting for
  # the shared batch run (~2.3 min of the ASan pass), which the broken
  # session's test then made alone (~200 s).
  SLOW "Batch.BrokenSessionIsReportedAndTheOthersCompleteCorrectly:Batch.IndexHtmlLoadsInHeadlessChromium:Batch.RerunRecomputesNothingUntilAnInputChangesOrForce:Batch.SecondRunIntoTheReportIsRefusedAndAKilledRunResumes:Batch.ThreeShardsMergeToTheSummaryOfOneRun:Batch.SessionAxisReachesTheRewardMap:Batch.GroupsPairEnhancedWithVirtualFrameSessions")
