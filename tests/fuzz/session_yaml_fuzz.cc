// session.yaml, the manifest (lib/io/session_manifest_reader.cc).
#include "fuzz_target.h"
#include "pushlab/io/session_manifest.h"

PUSHLAB_FUZZ_TARGET(session_yaml) {
  pushlab::fuzz::write_fuzz_file("session.yaml", bytes);
  pushlab::read_session_manifest(pushlab::fuzz::fuzz_dir());
}
