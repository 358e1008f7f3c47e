#include "pushlab/report/time_axis.h"

#include <fmt/format.h>

#include <cmath>

namespace pushlab {

SessionTimeAxis session_time_axis(double recording_start) {
  SessionTimeAxis axis;
  // A whole second keeps the label exact and short; 0 (a generated session)
  // keeps the plain label.
  axis.origin =
      std::isfinite(recording_start) ? std::floor(recording_start) : 0;
  if (axis.origin == 0) {
    axis.origin = 0;  // no "-0"
    axis.label = "session time t (s)";
  } else {
    axis.label = fmt::format("time since t = {:.0f} s on the session clock (s)",
                             axis.origin);
  }
  return axis;
}

void place_on_time_axis(Panel& panel, const SessionTimeAxis& axis) {
  const double o = axis.origin;
  if (o == 0) return;
  for (Series& s : panel.series) {
    for (double& x : s.x) x -= o;
  }
  for (Span& span : panel.spans) span.x0 -= o, span.x1 -= o;
  for (RefLine& line : panel.lines) {
    if (line.vertical) line.value -= o;
  }
  for (Label& label : panel.labels) label.x -= o;
  for (Polygon& polygon : panel.polygons) {
    for (double& x : polygon.x) x -= o;
  }
  if (panel.raster) panel.raster->x0 -= o, panel.raster->x1 -= o;
  if (panel.x_range) panel.x_range->first -= o, panel.x_range->second -= o;
}

}  // namespace pushlab
