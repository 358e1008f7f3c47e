// biotac.csv in the native CSV form or the ROS form (`rostopic echo -p`),
// told apart by its header (lib/io/biotac_reader.cc), with session.yaml's
// defaults: Shadow hand finger order, push finger ff.
#include "fuzz_target.h"
#include "pushlab/io/biotac_log.h"

PUSHLAB_FUZZ_TARGET(biotac_csv) {
  const std::string path = pushlab::fuzz::write_fuzz_file("biotac.csv", bytes);
  pushlab::read_biotac_log(path, {"ff", "mf", "rf", "lf", "th"}, "ff");
}
