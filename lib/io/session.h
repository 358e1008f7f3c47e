#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pushlab/io/bag_streams.h"
#include "pushlab/io/biotac_log.h"
#include "pushlab/io/camera_model.h"
#include "pushlab/io/push_log.h"
#include "pushlab/io/session_manifest.h"

namespace pushlab {

// What the video holds, from one pass over it.
struct VideoSummary {
  std::string path;  // video file or image directory
  bool image_dir = false;
  std::string timestamps;  // timestamps file, empty when from fps
  int width = 0;
  int height = 0;
  long frames = 0;
  std::optional<long> frame_count_hint;  // what the container announced
  bool broke_off = false;  // decoding stopped before the announced end
  long frames_lost = 0;    // before the last frame read (VideoSource::gaps)
  long frame_span = 0;     // first to last frame read, lost ones included
  double t_first = 0;      // session clock
  double t_last = 0;
  double fps = 0;  // estimate: (frame_span - 1) / (t_last - t_first)
};

// How much of a push's window [t_start + baseline_s[0], t_start +
// window_s[1]] the recording covers (video and BioTac both present).
struct PushCoverage {
  long long push_id = 0;
  long line = 0;
  double t_from = 0;
  double t_to = 0;
  double fraction = 0;  // 0 < fraction <= 1 (0 is an error)
};

struct Session {
  std::string dir;
  SessionManifest manifest;
  CameraModel camera;
  BiotacLog biotac;
  PushLog pushes;
  VideoSummary video;
  // The span both video and BioTac cover, on the session clock.
  double t_begin = 0;
  double t_end = 0;
  std::vector<PushCoverage> coverage;  // one per push, in file order
  std::vector<std::string> warnings;   // e.g. video broke off
  // Streams read from a bag: the clock each used and the other's lag.
  std::vector<StreamClock> clocks;
};

struct SessionOpenOptions {
  // Step through the whole video to count frames and check the timestamps;
  // otherwise the count comes from the timestamps file or the container.
  bool scan_video = true;
  // Keep only the BioTac rows within these margins (s before, s after) of
  // each push's span (push_spans); none keeps every row and column. The
  // statistics of Session::biotac (rows, gaps, rates) cover every row
  // either way.
  std::optional<std::pair<double, double>> biotac_margins_s;
};

// Every row of the session's BioTac log to `sinks` once more, keeping none
// (a CSV form is read again line by line; a bag's log is in memory).
void stream_biotac(const Session& session,
                   const std::vector<BiotacRowSink*>& sinks);

// The span of a push's timing around t_start: from the earliest of the
// baseline, window and first sample to the latest of them.
double timing_lead(const SessionManifest::Timing& timing);
double timing_tail(const SessionManifest::Timing& timing);
// Per push [t_start + lead - margins.first, t_start + tail + margins.second]
// on the session clock.
std::vector<std::pair<double, double>> push_spans(
    const PushLog& pushes, const SessionManifest::Timing& timing,
    const std::pair<double, double>& margins_s);

// Reads and cross-checks every file of a session; throws InputError with the
// first problem (file, line or key, what was expected).
Session open_session(const std::string& dir,
                     const SessionOpenOptions& options = {});

}  // namespace pushlab
