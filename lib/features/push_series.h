#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "pushlab/features/finger_features.h"
#include "pushlab/features/pdc_grid_sampler.h"
#include "pushlab/features/push_features.h"
#include "pushlab/io/extract_series.h"
#include "pushlab/track/track.h"

namespace pushlab {

// series.csv and signals.csv sample everything on one grid, t = k /
// kSeriesRate (pushlab/io/extract_series.h: their writer and their readers
// share it).

struct SeriesOptions {
  // The instant rule and the reference pose's lead, as for pushes.csv.
  FeatureOptions features;
  // The grid of a push runs from baseline_s[0] - lead_s to window_s[1] +
  // tail_s after t0.
  double lead_s = 0.7;
  double tail_s = 2.0;
  // The attitude between two tracked frames farther than this from t is
  // missing.
  double max_frame_gap_s = 0.1;
  // signals.csv: R_0 is the mean of the tracked frames within this long of
  // the first one.
  double first_frames_s = 1.0;
  // Fill SessionSeries::signals (which needs every row of the log in
  // memory); off, they are streamed with SignalRows instead.
  bool signals = true;
};

// One grid instant: each finger's PDC and the attitude (yaw, pitch, roll in
// degrees, Tait-Bryan z-y'-x'') relative to a reference rotation.
struct SeriesRow {
  double t = 0;  // relative to t_start (series) or the session clock (signals)
  std::vector<std::optional<double>> pdc;  // in SessionSeries::fingers order
  std::optional<Eigen::Vector3d> attitude_deg;
};

struct PushSeries {
  long long push_id = 0;
  std::vector<SeriesRow> rows;
};

struct SessionSeries {
  std::vector<std::string> fingers;  // th ff mf rf lf, those in the log
  std::vector<PushSeries> pushes;    // series.csv, push-log order
  std::vector<SeriesRow> signals;    // signals.csv
};

// The smoothed track's rotation at t, interpolated along the geodesic between
// the last tracked frame at or before t and the first at or after it;
// missing when either is more than max_gap_s from t.
std::optional<Eigen::Matrix3d> rotation_at(const Track& track, double t,
                                           double max_gap_s);

// Each push's series (fingers zeroed by that push's baselines, attitude
// relative to its reference pose) and the session's raw signals (attitude
// relative to R_0) on the 50 Hz grid (docs/methods.md section 1).
SessionSeries compute_session_series(const SessionManifest& manifest,
                                     const BiotacLog& biotac,
                                     const Track& track,
                                     const SessionFeatures& features,
                                     const SeriesOptions& options = {});

// signals.csv's rows one at a time, in order, as the BioTac log streams
// through sink(): the grid from the first to the last instant either stream
// has (the track is known), each finger's raw PDC by the instant rule, the
// attitude relative to R_0. Memory stays flat however long the log.
class SignalRows {
 public:
  using Emit = std::function<void(const SeriesRow&)>;
  SignalRows(const SessionManifest& manifest,
             const BiotacTimeline& biotac_times, const Track& track,
             const SeriesOptions& options, Emit emit);
  BiotacRowSink& sink() { return *sampler_; }
  // The log's fingers in th ff mf rf lf order, once the log began.
  const std::vector<std::string>& fingers() const {
    return sampler_->fingers();
  }

 private:
  const Track& track_;
  SeriesOptions options_;
  std::optional<Eigen::Matrix3d> r_0_;
  Emit emit_;
  SeriesRow row_;
  std::optional<PdcGridSampler> sampler_;
};

}  // namespace pushlab
