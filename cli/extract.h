#pragma once

#include <string>
#include <vector>

#include "command.h"
#include "pushlab/features/push_features.h"
#include "pushlab/io/session.h"
#include "pushlab/track/track.h"
#include "pushlab/track/tracker.h"

namespace pushlab {

// What `pushlab extract` computes, before anything is written.
struct Extraction {
  Session session;
  Track track;
  SessionFeatures features;
};

// Every file of the session that extract reads (provenance, batch).
std::vector<std::string> session_inputs(const Session& s);

// Opens the session, re-tracks the tag and computes the features; throws
// InputError for bad input (the tracker's included: tag never seen, ...).
Extraction extract_session(const std::string& session_dir,
                           const CommonOptions& common,
                           const FeatureOptions& options,
                           TrackOptions& track_options);

}  // namespace pushlab
