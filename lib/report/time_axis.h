#pragma once

#include <string>

#include "pushlab/report/plot.h"

namespace pushlab {

// An x axis of session time. Times since 1970 (ROS clocks, ~1.6e9 s) leave a
// plot no digits for the seconds (ticks "1.581 ... 1.581 (x10^9)"), so the
// axis runs from the whole second at or before the recording's start, and
// its label says so. A clock that starts within [0, 1) s keeps "t (s)".
struct SessionTimeAxis {
  double origin = 0;  // subtracted from every session time drawn
  std::string label;  // the x label, with the origin when it is not 0
};

SessionTimeAxis session_time_axis(double recording_start);

// Moves everything in `panel` drawn at a session time x (series, spans,
// vertical lines, labels, polygons, raster, x range) to x - axis.origin:
// panels are built on the session clock and moved once, so that no element
// is left behind on the absolute axis. The caller sets x_label = axis.label
// on the panels that show it.
void place_on_time_axis(Panel& panel, const SessionTimeAxis& axis);

}  // namespace pushlab
