#pragma once

#include <string>

#include "pushlab/features/push_features.h"
#include "pushlab/haptic/haptic_features.h"

namespace pushlab {

// Why a push's features are missing, for pushes.csv's `reason` (docs/cli.md):
// "window past the recording", "no BioTac samples in the window", "BioTac
// samples missing in the window (a gap)", "tag tracked in 31 % of the
// window", "no tracked frame for the reference pose", joined by "; ", with
// "haptic: " / "visual: " saying which features they take. Empty when
// haptic_ok and visual_ok.
std::string missing_reason(const PushFeatures& push, const PdcSignal& signal,
                           const Track& track,
                           const SessionManifest::Timing& timing,
                           const FeatureOptions& options);

}  // namespace pushlab
