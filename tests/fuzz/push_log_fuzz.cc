// pushes.csv of a session, the push command log (lib/io/push_log_reader.cc).
#include "fuzz_target.h"
#include "pushlab/io/push_log.h"

PUSHLAB_FUZZ_TARGET(push_log) {
  pushlab::read_push_log(pushlab::fuzz::write_fuzz_file("pushes.csv", bytes));
}
