#pragma once

#include <optional>
#include <string>
#include <vector>

#include "pushlab/io/extract_series.h"
#include "pushlab/stats/pointwise.h"

namespace pushlab {

// Disturbances of a grasp or a push (section 4.7, docs/methods.md section
// 8): sudden changes of a finger's PDC or of the object's attitude that the
// commanded pushes do not explain, found in extract's 50 Hz signals.

// A stretch of the session in which each channel's expected course is
// known: outside the pushes a flat signal, inside a push the course its
// repeats (or a smooth fit of its own series) predict.
struct ResidualSegment {
  std::optional<long long> push_id;  // none: outside the commanded pushes
  double t0 = 0;        // session time of grid time 0 (a push's t_start)
  GridSeries measured;  // channels as SeriesChannels, times from t0
  // expected[channel][k]; empty: flat (judged against the level before)
  std::vector<GridCurve> expected;
  // repeats[i][channel][k]: the command's repeats (the push among them) on
  // this grid; when given, the expected rate is their median rate, else
  // the rate of `expected`.
  std::vector<std::vector<GridCurve>> repeats;
  double time(size_t k) const { return t0 + measured.time(k); }
};

// Every constant of the definitions; the thresholds themselves come from
// each channel's noise in the session (methods.md section 8).
struct DisturbanceSettings {
  double lag_s = 0.1;              // h: rate = (r(t + h) - r(t - h)) / 2h
  double threshold_sd = 8;         // sudden: |rate| > this x its robust sd
  double phase_s = 0.5;            // in pushes, also the sd at t_rel +- this
  double band_sd = 3;              // departure: |r - pre| > this x level sd
  double merge_s = 1.0;            // sudden changes this close are one
  double pre_s = 1.0;              // pre-disturbance level: median over this
  double trend_s = 0.5;            // onset: off the line fitted over this
  double settle_fraction = 0.1;    // recovery band: max(band, this x |peak|)
  double hold_s = 0.5;             // back within the band for this long
  double post_s = 0.5;             // residual offset: the segment's last post_s
  double attitude_back_deg = 1.0;  // held: attitude offset within this
};

// What the session's noise makes of a channel.
struct ChannelNoise {
  std::string channel;
  long n = 0;                       // rates it was estimated from
  std::optional<double> rate_sd;    // robust sd of the rate (unit/s)
  std::optional<double> threshold;  // threshold_sd x rate_sd
  std::optional<double> level_sd;   // sqrt(2) h rate_sd: sd of one value
  // Inside pushes: the largest robust sd of the rate at one phase.
  std::optional<double> phase_rate_sd_max;
};

struct Disturbance {
  double t = 0;      // onset, session clock
  double t_end = 0;  // last sudden change + h
  size_t segment = 0;
  std::optional<long long> push_id;  // none: during the grasp, no push
  std::vector<bool> felt;            // per channel: a sudden change
  std::vector<std::string> fingers;  // the fingers that felt it
  // Per channel: the level before, and the deviation from it of largest
  // magnitude (signed) and left at the end of the segment.
  std::vector<std::optional<double>> pre, peak, offset;
  std::optional<double> peak_attitude_deg;    // |(yaw, pitch, roll) dev.|
  std::optional<double> offset_attitude_deg;  // the same at the end
  std::optional<double> recovery_s;           // back within the band, from t
  std::optional<bool> held;                   // attitude back, support PDC kept
  double strength = 0;  // largest |rate| / threshold of the fingers' rates
};

// A sudden change of the attitude that no finger felt: not a disturbance
// (the tilt of a near-frontal tag can jump by degrees, methods.md section
// 1), reported for what it is.
struct SuddenChange {
  double t = 0;
  std::string channel;
  double rate = 0;  // largest |rate| (unit/s)
  double duration_s = 0;
};

struct DisturbanceReport {
  std::vector<ChannelNoise> noise;          // per channel
  std::vector<Disturbance> disturbances;    // in time order
  std::vector<SuddenChange> attitude_only;  // in time order
};

// roles: each finger's role (push | spring | other), as channels.fingers.
// Throws SettingError for settings out of range.
DisturbanceReport find_disturbances(
    const SeriesChannels& channels, const std::vector<std::string>& roles,
    const std::vector<ResidualSegment>& segments,
    const DisturbanceSettings& settings = {});

}  // namespace pushlab
