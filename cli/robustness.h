#pragma once

// Shared by the files of `pushlab robustness` (docs/cli.md).

#include <string>
#include <vector>

#include "pushlab/features/disturbances.h"
#include "pushlab/io/extract_series.h"
#include "pushlab/io/push_log.h"

namespace pushlab {

struct RobustnessContext {
  std::string session;
  const SignalTable* signals = nullptr;
  const PushLog* pushes = nullptr;
  double window_end_s = 7.0;  // push windows, for shading
  // The three fingers drawn (push and support), as channel indices.
  std::vector<size_t> fingers;
  std::vector<std::string> roles;  // of every finger channel
};

// OUT/robustness.png: the whole session, the disturbances marked.
void plot_robustness_overview(const std::string& png_path,
                              const RobustnessContext& context,
                              const DisturbanceReport& report);
// OUT/disturbance_<i>.png: PDC of the three fingers and the attitude around
// one disturbance against their expected course (Figs. 4.36-4.39).
void plot_disturbance(const std::string& png_path,
                      const RobustnessContext& context,
                      const ResidualSegment& segment, const Disturbance& d,
                      size_t index);

}  // namespace pushlab
