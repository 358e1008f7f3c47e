#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "pushlab/io/biotac_log.h"
#include "pushlab/io/session_manifest.h"

namespace pushlab {

// One finger's PDC on the session clock (docs/methods.md section 1, "Haptic
// signal"): the BioTac clock offset is applied once, here.
struct PdcSignal {
  std::vector<double> t;    // session clock, strictly increasing
  std::vector<double> pdc;  // raw counts
};

// The push finger's PDC of `log` with t = biotac t + clock_offset_s. Throws
// InputError naming the log when the finger has no PDC column.
PdcSignal pdc_signal(const BiotacLog& log, const std::string& finger,
                     double clock_offset_s);

struct HapticOptions {
  double average_half_width_s = 0.025;  // samples within +-25 ms are averaged
  double max_gap_s = 0.1;  // a longer gap around an instant: value missing
};

// PDC at instant `t`: the mean of the samples within +-25 ms, else the linear
// interpolation of the two neighbours. Missing when `t` lies outside the log
// or the samples bracketing it are more than max_gap_s apart.
std::optional<double> pdc_at(const PdcSignal& signal, double t,
                             const HapticOptions& options = {});

// Whether samples cover [from, to] with no stretch over max_gap_s without
// one, the two ends included (false when no sample lies there).
bool pdc_covers(const PdcSignal& signal, double from, double to,
                const HapticOptions& options = {});

// Mean PDC over [from, to] (both ends included). Missing when the window is
// not covered (pdc_covers).
std::optional<double> pdc_baseline(const PdcSignal& signal, double from,
                                   double to,
                                   const HapticOptions& options = {});

// The haptic features of one push.
struct HapticFeatures {
  std::optional<double> baseline;          // counts
  std::array<std::optional<double>, 4> p;  // zeroed PDC at the instants
  // All four present, or all missing (haptic_ok = 0).
  std::optional<double> pk1, pk2, pk3;  // counts/s
  std::optional<double> pk4;            // counts
  bool haptic_ok = false;
  // The PDC took one value from the baseline to the last instant: a push
  // always moves it, so the sensor was dead (pk1..pk4 missing).
  bool pdc_constant = false;
};

// Whether the samples in [from, to] (two or more) all have one PDC value.
bool pdc_constant(const PdcSignal& signal, double from, double to);

// pk1..pk4 of a push starting at t0 (session clock) with the session's
// timing: p(s) = PDC(t0 + s) - baseline over t0 + baseline_s,
// pk_j = (p(s_j) - p(s_{j-1})) / (s_j - s_{j-1}) for j = 1..3, pk4 = p(s_3).
// Anything missing stays missing (never zero); when one instant or the
// baseline is missing, or the PDC is constant over them (pdc_constant),
// pk1..pk4 are all missing.
HapticFeatures compute_haptic_features(const PdcSignal& signal, double t0,
                                       const SessionManifest::Timing& timing,
                                       const HapticOptions& options = {});

}  // namespace pushlab
