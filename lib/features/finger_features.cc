#include "pushlab/features/finger_features.h"

#include <algorithm>
#include <cmath>

namespace pushlab {

std::vector<FingerSignal> finger_signals(const SessionManifest& manifest,
                                         const BiotacLog& log) {
  std::vector<FingerSignal> out;
  for (const std::string& finger : finger_names()) {
    if (!log.pdc.count(finger)) continue;
    FingerSignal f;
    f.finger = finger;
    f.role = finger == manifest.push_finger     ? "push"
             : finger == manifest.spring_finger ? "spring"
                                                : "other";
    f.signal = pdc_signal(log, finger, manifest.biotac.clock_offset_s);
    out.push_back(std::move(f));
  }
  return out;
}

FingerFeatures compute_finger_features(const FingerSignal& finger, double t0,
                                       const SessionManifest::Timing& timing,
                                       const HapticOptions& options) {
  FingerFeatures f;
  f.finger = finger.finger;
  f.role = finger.role;
  const PdcSignal& signal = finger.signal;
  f.baseline = pdc_baseline(signal, t0 + timing.baseline_s[0],
                            t0 + timing.baseline_s[1], options);
  if (!f.baseline) return f;
  for (int j = 0; j < 4; ++j) {
    const std::optional<double> raw =
        pdc_at(signal, t0 + timing.samples_s[j], options);
    if (raw) f.pdc[j] = *raw - *f.baseline;
  }

  const double from = t0 + timing.window_s[0];
  const double to = t0 + timing.window_s[1];
  if (!pdc_covers(signal, from, to, options)) return f;
  const std::vector<double>& ts = signal.t;
  const size_t lo = std::lower_bound(ts.begin(), ts.end(), from) - ts.begin();
  const size_t hi = std::upper_bound(ts.begin(), ts.end(), to) - ts.begin();
  for (size_t i = lo; i < hi; ++i) {
    // At a sample time pdc_at is the mean over +-25 ms.
    const std::optional<double> raw = pdc_at(signal, ts[i], options);
    if (!raw) continue;
    const double zeroed = *raw - *f.baseline;
    if (!f.pdc_peak || std::fabs(zeroed) > std::fabs(*f.pdc_peak)) {
      f.pdc_peak = zeroed;
      f.t_peak = ts[i] - t0;
    }
  }
  return f;
}

}  // namespace pushlab
