#include "pushlab/features/missing_reason.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace pushlab {
namespace {

std::string haptic_reason(double t0, const HapticFeatures& haptic,
                          const PdcSignal& signal,
                          const SessionManifest::Timing& timing) {
  if (haptic.pdc_constant) {
    return "push finger's PDC constant through the window (sensor dead?)";
  }
  const double from = t0 + std::min(timing.baseline_s[0], timing.samples_s[0]);
  const double to = t0 + std::max(timing.baseline_s[1], timing.samples_s[3]);
  if (signal.t.empty() || to < signal.t.front() || from > signal.t.back()) {
    return "no BioTac samples in the window";
  }
  if (from < signal.t.front() || to > signal.t.back()) {
    return "window past the BioTac log";
  }
  return "BioTac samples missing in the window (a gap)";
}

std::string visual_reason(double t0, const VisualFeatures& v,
                          const Track& track,
                          const SessionManifest::Timing& timing,
                          const FeatureOptions& options) {
  const double from = t0 + timing.window_s[0], to = t0 + timing.window_s[1];
  if (track.frames.empty() || to < track.frames.front().t ||
      from > track.frames.back().t) {
    return "window past the recording (no video frame in it)";
  }
  const double dt = track.frames.size() > 1
                        ? (track.frames.back().t - track.frames.front().t) /
                              static_cast<double>(track.frames.size() - 1)
                        : 0;
  if (from < track.frames.front().t - dt || to > track.frames.back().t + dt) {
    return "window past the recording";
  }
  if (v.tracked_frac && *v.tracked_frac < options.min_tracked_frac) {
    return fmt::format(
        "tag tracked in {:.0f} % of the window (at least {:g} "
        "% needed)",
        std::floor(100 * *v.tracked_frac), 100 * options.min_tracked_frac);
  }
  return "no tracked frame for the reference pose";
}

}  // namespace

std::string missing_reason(const PushFeatures& push, const PdcSignal& signal,
                           const Track& track,
                           const SessionManifest::Timing& timing,
                           const FeatureOptions& options) {
  const double t0 = push.push.t_start;
  const std::string haptic =
      push.haptic.haptic_ok ? ""
                            : haptic_reason(t0, push.haptic, signal, timing);
  const std::string visual =
      push.visual.visual_ok
          ? ""
          : visual_reason(t0, push.visual, track, timing, options);
  if (!haptic.empty() && !visual.empty()) {
    return "haptic: " + haptic + "; visual: " + visual;
  }
  if (!haptic.empty()) return "haptic: " + haptic;
  if (!visual.empty()) return "visual: " + visual;
  return "";
}

}  // namespace pushlab
