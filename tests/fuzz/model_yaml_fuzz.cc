// The push-and-support model file of `pushlab model` and `fit --model`
// (lib/models/push_support_model_reader.cc), and the predictions made from
// what it accepts: a file that reads must not break the equations.
#include "fuzz_target.h"
#include "pushlab/models/push_support_model.h"

PUSHLAB_FUZZ_TARGET(model_yaml) {
  const pushlab::PushSupportInput input = pushlab::read_push_support_input(
      pushlab::fuzz::write_fuzz_file("model.yaml", bytes));
  pushlab::predict_push_support(input);
}
