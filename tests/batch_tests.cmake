# pushlab batch and pushlab merge (issue 6).
pushlab_test(batch_test batch_test.cc)
