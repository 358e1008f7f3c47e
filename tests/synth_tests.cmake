pushlab_test(synth_protocol_test synth_protocol_test.cc)
pushlab_test(synth_truth_test synth_truth_test.cc LABEL sessions)
pushlab_test(synth_session_test synth_session_test.cc LABEL sessions
  SLOW "Synth/EveryExperiment.*:Synth.TagIsDetectedWhereTruthProjectsItAt*")
pushlab_test(ros_messages_test ros_messages_test.cc)
pushlab_test(synth_bag_test synth_bag_test.cc LABEL sessions)
