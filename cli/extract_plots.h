#pragma once

#include <string>

#include "pushlab/features/pdc_envelope.h"
#include "pushlab/features/push_features.h"
#include "pushlab/io/session.h"
#include "pushlab/track/track.h"

namespace pushlab {

// OUT/signals.png: raw and zeroed push-finger PDC and the object's
// yaw/pitch/roll over the session, push windows shaded; the PDC from the
// envelope of [t_begin, t_end] gathered as the log streamed (every sample of
// a short log).
void plot_session_signals(const std::string& png_path, const Session& session,
                          const PdcEnvelope& envelope, const Track& track,
                          const SessionFeatures& features);

// OUT/pushes/<push_id>.png: zeroed PDC with the four samples and the pk
// lines; rotation angles relative to R_ref with t* marked.
void plot_push(const std::string& png_path, const Session& session,
               const Track& track, const PushFeatures& push);

}  // namespace pushlab
