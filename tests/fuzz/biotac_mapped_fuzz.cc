// biotac.csv of another layout read through session.yaml's biotac.columns
// and biotac.time_unit (docs/session-format.md): a lab script's one-finger
// log with epoch-millisecond `timestamp`, pdc, pac1..pac22, ele1..ele19.
#include "fuzz_target.h"
#include "pushlab/io/biotac_log.h"

PUSHLAB_FUZZ_TARGET(biotac_mapped) {
  const std::string path = pushlab::fuzz::write_fuzz_file("biotac.csv", bytes);
  pushlab::BiotacReadOptions options;
  options.columns = {{"t", "timestamp"},
                     {"ff_pdc", "pdc"},
                     {"ff_pac", "pac*"},
                     {"ff_e", "ele*"}};
  options.time_unit = "ms";
  pushlab::read_biotac_log(path, {"ff", "mf", "rf", "lf", "th"}, "ff", options);
}
