pushlab_test(csv_test csv_test.cc)
pushlab_test(io_manifest_test io_manifest_test.cc)
pushlab_test(io_camera_test io_camera_test.cc)
pushlab_test(io_biotac_test io_biotac_test.cc)
pushlab_test(biotac_stream_test biotac_stream_test.cc)
pushlab_test(io_session_test io_session_test.cc)
pushlab_test(extract_series_test extract_series_test.cc)
pushlab_test(bag_reader_test bag_reader_test.cc)
pushlab_test(io_biotac_columns_test io_biotac_columns_test.cc)
pushlab_test(bag_sessions_test bag_sessions_test.cc LABEL sessions SLOW "BagSessionsSweep.*")
pushlab_test(output_safety_test output_safety_test.cc
  SESSIONS "OutputApart.ExtractIntoItsSessionOrBelowItIsRefused:OutputDir.KilledExtractLeavesThePreviousResultByteForByte:OutputDir.FullDiskIsExitTwoWithThePreviousResultIntact:OutputDir.FullDiskWhileWritingAFigureIsExitTwoWithThePreviousResultIntact:OutputDir.FullDiskWhileImportingFramesIsExitTwoWithThePreviousIntact")
pushlab_test(usage_messages_test usage_messages_test.cc
  SESSIONS "ExtractReasons.*")
# The catalogue of damaged recordings (docs/session-format.md).
pushlab_test(damaged_video_test damaged_video_test.cc
  SESSIONS "DamagedVideo.*")
pushlab_test(damaged_biotac_test damaged_biotac_test.cc LABEL sessions)
pushlab_test(damaged_pushes_test damaged_pushes_test.cc LABEL sessions)
pushlab_test(resource_limits_test resource_limits_test.cc)
