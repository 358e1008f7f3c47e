#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "pushlab/haptic/haptic_features.h"
#include "pushlab/io/biotac_log.h"
#include "pushlab/io/session_manifest.h"

namespace pushlab {

// One finger's PDC on the session clock with its part in the grasp.
struct FingerSignal {
  std::string finger;  // th ff mf rf lf
  std::string role;    // push | spring | other
  PdcSignal signal;
};

// Every finger with a PDC column in `log`, in the order th ff mf rf lf; the
// role from the manifest's push_finger and spring_finger.
std::vector<FingerSignal> finger_signals(const SessionManifest& manifest,
                                         const BiotacLog& log);

// One finger around one push (docs/methods.md section 1, "Every finger").
struct FingerFeatures {
  std::string finger;
  std::string role;
  std::optional<double> baseline;            // counts, mean over baseline_s
  std::array<std::optional<double>, 4> pdc;  // zeroed, at samples_s
  std::optional<double> pdc_peak;            // zeroed, largest |.| in window
  std::optional<double> t_peak;              // s after t0
};

// The finger's zeroed PDC at the four sampling instants (the instant rule of
// pdc_at) and its signed extreme over window_s on the signal averaged over
// +-25 ms, taken at the samples there (the first one on ties). The peak is
// missing when samples do not cover the window (pdc_covers); everything
// zeroed is missing without a baseline.
FingerFeatures compute_finger_features(const FingerSignal& finger, double t0,
                                       const SessionManifest::Timing& timing,
                                       const HapticOptions& options = {});

}  // namespace pushlab
