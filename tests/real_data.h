#pragma once

// The real recordings written by other people's tools (their README says
// what each folder holds): $PUSHLAB_REAL_DATA, else a `shared/real` folder
// beside the checkout or one of its parents. Empty when neither exists; a
// test that needs them then fails saying so.

#include <cstdlib>
#include <filesystem>

#include "test_support.h"

namespace pushlab::test {

inline std::filesystem::path real_data_dir() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("PUSHLAB_REAL_DATA"); env && *env) {
    return env;
  }
  std::error_code ec;
  for (fs::path p = build_dir(); !p.empty(); p = p.parent_path()) {
    if (fs::is_directory(p / "shared" / "real", ec)) {
      return p / "shared" / "real";
    }
    if (p == p.parent_path()) break;
  }
  return {};
}

}  // namespace pushlab::test
