#include "pushlab/haptic/haptic_features.h"

#include <fmt/format.h>

#include <algorithm>

#include "pushlab/io/input_error.h"

namespace pushlab {

PdcSignal pdc_signal(const BiotacLog& log, const std::string& finger,
                     double clock_offset_s) {
  const auto it = log.pdc.find(finger);
  if (it == log.pdc.end()) {
    throw_in_file(log.file,
                  fmt::format("no PDC column for finger '{}'; expected "
                              "column {}_pdc",
                              finger, finger));
  }
  PdcSignal s;
  s.t.reserve(log.t.size());
  for (double t : log.t) s.t.push_back(t + clock_offset_s);
  s.pdc = it->second;
  return s;
}

std::optional<double> pdc_at(const PdcSignal& signal, double t,
                             const HapticOptions& options) {
  const std::vector<double>& ts = signal.t;
  if (ts.empty() || t < ts.front() || t > ts.back()) return std::nullopt;
  // b: first sample at or after t; a: last sample at or before t.
  const size_t b = std::lower_bound(ts.begin(), ts.end(), t) - ts.begin();
  const size_t a = ts[b] == t ? b : b - 1;
  // Inside a gap the neighbours are too far apart to say anything.
  if (ts[b] - ts[a] > options.max_gap_s) return std::nullopt;

  const double h = options.average_half_width_s;
  size_t lo = std::lower_bound(ts.begin(), ts.end(), t - h) - ts.begin();
  double sum = 0;
  int n = 0;
  for (size_t i = lo; i < ts.size() && ts[i] <= t + h; ++i) {
    sum += signal.pdc[i];
    ++n;
  }
  if (n > 0) return sum / n;
  const double w = (t - ts[a]) / (ts[b] - ts[a]);
  return signal.pdc[a] + w * (signal.pdc[b] - signal.pdc[a]);
}

bool pdc_covers(const PdcSignal& signal, double from, double to,
                const HapticOptions& options) {
  const std::vector<double>& ts = signal.t;
  const size_t lo = std::lower_bound(ts.begin(), ts.end(), from) - ts.begin();
  const size_t hi = std::upper_bound(ts.begin(), ts.end(), to) - ts.begin();
  if (lo >= hi) return false;
  double worst = std::max(ts[lo] - from, to - ts[hi - 1]);
  for (size_t i = lo + 1; i < hi; ++i)
    worst = std::max(worst, ts[i] - ts[i - 1]);
  return worst <= options.max_gap_s;
}

std::optional<double> pdc_baseline(const PdcSignal& signal, double from,
                                   double to, const HapticOptions& options) {
  if (!pdc_covers(signal, from, to, options)) return std::nullopt;
  const std::vector<double>& ts = signal.t;
  const size_t lo = std::lower_bound(ts.begin(), ts.end(), from) - ts.begin();
  const size_t hi = std::upper_bound(ts.begin(), ts.end(), to) - ts.begin();
  double sum = 0;
  for (size_t i = lo; i < hi; ++i) sum += signal.pdc[i];
  return sum / static_cast<double>(hi - lo);
}

bool pdc_constant(const PdcSignal& signal, double from, double to) {
  const std::vector<double>& ts = signal.t;
  const size_t lo = std::lower_bound(ts.begin(), ts.end(), from) - ts.begin();
  const size_t hi = std::upper_bound(ts.begin(), ts.end(), to) - ts.begin();
  if (hi < lo + 2) return false;
  for (size_t i = lo + 1; i < hi; ++i) {
    if (signal.pdc[i] != signal.pdc[lo]) return false;
  }
  return true;
}

HapticFeatures compute_haptic_features(const PdcSignal& signal, double t0,
                                       const SessionManifest::Timing& timing,
                                       const HapticOptions& options) {
  HapticFeatures f;
  f.baseline = pdc_baseline(signal, t0 + timing.baseline_s[0],
                            t0 + timing.baseline_s[1], options);
  const auto& s = timing.samples_s;
  for (int j = 0; j < 4; ++j) {
    const std::optional<double> raw = pdc_at(signal, t0 + s[j], options);
    if (raw && f.baseline) f.p[j] = *raw - *f.baseline;
  }
  auto slope = [&](int j) -> std::optional<double> {
    if (!f.p[j] || !f.p[j - 1]) return std::nullopt;
    return (*f.p[j] - *f.p[j - 1]) / (s[j] - s[j - 1]);
  };
  f.pk1 = slope(1);
  f.pk2 = slope(2);
  f.pk3 = slope(3);
  f.pk4 = f.p[3];
  f.pdc_constant =
      pdc_constant(signal, t0 + std::min(timing.baseline_s[0], s[0]),
                   t0 + std::max(timing.baseline_s[1], s[3]));
  f.haptic_ok = f.pk1 && f.pk2 && f.pk3 && f.pk4 && !f.pdc_constant;
  // One instant lost makes the push's haptic features missing as a whole:
  // a partial feature vector would enter the rewards as if complete.
  if (!f.haptic_ok) f.pk1 = f.pk2 = f.pk3 = f.pk4 = std::nullopt;
  return f;
}

}  // namespace pushlab
