#pragma once

#include <vector>

#include "pushlab/features/disturbances.h"
#include "pushlab/io/extract_series.h"
#include "pushlab/io/push_log.h"

namespace pushlab {

struct SegmentSettings {
  // A command with at least min_repeats pushes: each is expected at the
  // pointwise median of the others, at the median rate of all of them
  // (one disturbed repeat among three moves neither); fewer: at a robust
  // local quadratic fit (LOWESS) of its own series over +-smooth_s.
  long min_repeats = 3;
  double smooth_s = 1.0;
};

// The stretches in which disturbances are looked for (docs/methods.md
// section 8): each push from the start of its series to the start of the
// next push's, against its expected course (series.csv); the rest of each
// grasp (signals.csv) against a flat signal. The time between the pushes
// of two sequences (release and regrasp) is left out. Throws InputError
// naming series.csv for a push it lacks or channels unlike signals.csv's.
std::vector<ResidualSegment> disturbance_segments(
    const PushLog& pushes, const PushSeriesTable& series,
    const SignalTable& signals, const SegmentSettings& settings = {});

}  // namespace pushlab
