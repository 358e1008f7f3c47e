pushlab_test(csv_test csv_test.cc)
