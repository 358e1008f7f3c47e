#pragma once

#include <functional>
#include <string>
#include <vector>

#include "pushlab/features/push_features.h"
#include "pushlab/features/push_series.h"
#include "pushlab/io/csv_writer.h"

namespace pushlab {

// fingers.csv: session,push_id,finger,role,pdc_0..pdc_3,pdc_peak,t_peak, one
// row per push (push-log order) and finger (th ff mf rf lf, those logged).
std::string finger_table_csv(const SessionFeatures& features);
// series.csv: push_id,t_rel,<f>_pdc...,yaw_deg,pitch_deg,roll_deg.
std::string series_table_csv(const SessionSeries& series);
// The same in pieces of about 1 MB, in order (a long session's table).
void series_table_pieces(const SessionSeries& series,
                         const std::function<void(const std::string&)>& put);
// signals.csv: t,<f>_pdc...,yaw_deg,pitch_deg,roll_deg.
std::string signals_table_csv(const SessionSeries& series);
// Its header and one row's cells after t, for writing it row by row.
std::vector<std::string> signals_table_header(
    const std::vector<std::string>& fingers);
void signal_cells(CsvWriter& csv, const SeriesRow& row);

}  // namespace pushlab
