#pragma once

// Shared by the files of `pushlab repeatability` (docs/cli.md).

#include <string>
#include <vector>

#include "pushlab/io/extract_series.h"
#include "pushlab/stats/repeatability.h"

namespace pushlab {

// The repeats of one command as series.csv holds them.
struct RepeatCurves {
  std::string session;
  std::string push_finger;  // whose PDC is drawn
  const CommandRepeatability* command = nullptr;
  std::vector<const PushCurves*> repeats;
};

// OUT/repeats_<theta>_<alpha>_<P_l>.png: the push finger's zeroed PDC and
// yaw, pitch, roll of every repeat, with their mean and a +-1 sd band
// (Figs. 4.11-4.14).
void plot_repeats(const std::string& png_path, const RepeatCurves& curves,
                  const SeriesChannels& channels);

}  // namespace pushlab
