#pragma once

#include <algorithm>
#include <thread>

namespace pushlab {

// What a `jobs` setting of 0 means everywhere ("all cores", docs/cli.md -j):
// the machine's hardware threads, at least 1.
inline int all_cores() {
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

// A `jobs` setting resolved: itself when positive, else all_cores().
inline int resolve_jobs(int jobs) { return jobs > 0 ? jobs : all_cores(); }

}  // namespace pushlab
