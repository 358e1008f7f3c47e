#pragma once

#include <string>

#include "command.h"
#include "features/push_features.h"
#include "io/session.h"
#include "track/track.h"
#include "track/tracker.h"

namespace pushlab {

// What `pushlab extract` computes, before anything is written.
struct Extraction {
  Session session;
  Track track;
  SessionFeatures features;
};

// Opens the session, re-tracks the tag and computes the features; throws
// InputError for bad input (the tracker's included: tag never seen, ...).
Extraction extract_session(const std::string& session_dir,
                           const CommonOptions& common,
                           const FeatureOptions& options,
                           TrackOptions& track_options);

}  // namespace pushlab
