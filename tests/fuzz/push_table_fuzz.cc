// A push table (extract's pushes.csv) as reward-map, fit and learn read it
// (lib/io/push_table_reader.cc), with what they ask of it next.
#include "fuzz_target.h"
#include "pushlab/io/push_table_reader.h"

PUSHLAB_FUZZ_TARGET(push_table) {
  const pushlab::PushTable table = pushlab::read_push_table(
      pushlab::fuzz::write_fuzz_file("pushes.csv", bytes));
  pushlab::table_session_name(table);
  pushlab::absent_columns_text(table, {"pk1", "pk2", "pk4", "delta_deg"});
}
