#pragma once

#include <time.h>

namespace pushlab {

// CPU time the calling thread has used (s): what each stage of re-tracking
// costs, whichever thread runs it (scripts/bench-extract's split).
inline double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) +
         1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace pushlab
