#pragma once

#include <string>
#include <utility>
#include <vector>

#include "command.h"
#include "pushlab/features/push_features.h"
#include "pushlab/features/push_series.h"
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
// The BioTac log is kept only around the pushes (kept_biotac_margins).
Extraction extract_session(const std::string& session_dir,
                           const CommonOptions& common,
                           const FeatureOptions& options,
                           TrackOptions& track_options);

// How far past each push's timing extract keeps the BioTac rows: the series'
// lead and tail and the push figure's 0.2 s and 1.2 s, and beyond them the
// reach of the instant rule (the +-25 ms average, a gap's neighbours).
std::pair<double, double> kept_biotac_margins(const SeriesOptions& series);

}  // namespace pushlab
