#include "pushlab/features/finger_tables.h"

#include "pushlab/io/csv_writer.h"

namespace pushlab {
namespace {

// The header after the time columns: one PDC per finger, then the attitude.
std::vector<std::string> signal_header(
    std::vector<std::string> header, const std::vector<std::string>& fingers) {
  for (const std::string& f : fingers) header.push_back(f + "_pdc");
  header.insert(header.end(), {"yaw_deg", "pitch_deg", "roll_deg"});
  return header;
}

}  // namespace

void signal_cells(CsvWriter& csv, const SeriesRow& row) {
  for (const std::optional<double>& pdc : row.pdc) csv.cell(pdc);
  for (int k = 0; k < 3; ++k) {
    csv.cell(row.attitude_deg ? std::optional<double>((*row.attitude_deg)[k])
                              : std::nullopt);
  }
  csv.end_row();
}

std::string finger_table_csv(const SessionFeatures& features) {
  CsvWriter csv({"session", "push_id", "finger", "role", "pdc_0", "pdc_1",
                 "pdc_2", "pdc_3", "pdc_peak", "t_peak"});
  for (const PushFeatures& push : features.pushes) {
    for (const FingerFeatures& f : push.fingers) {
      csv.cell(features.session)
          .cell(push.push.push_id)
          .cell(f.finger)
          .cell(f.role);
      for (const std::optional<double>& p : f.pdc) csv.cell(p);
      csv.cell(f.pdc_peak).cell(f.t_peak);
      csv.end_row();
    }
  }
  return csv.text();
}

void series_table_pieces(const SessionSeries& series,
                         const std::function<void(const std::string&)>& put) {
  CsvWriter csv(signal_header({"push_id", "t_rel"}, series.fingers));
  for (const PushSeries& push : series.pushes) {
    for (const SeriesRow& row : push.rows) {
      csv.cell(push.push_id).cell(row.t);
      signal_cells(csv, row);
    }
    if (csv.text().size() > (1 << 20)) put(csv.take_text());
  }
  put(csv.take_text());
}

std::string series_table_csv(const SessionSeries& series) {
  std::string text;
  series_table_pieces(series,
                      [&text](const std::string& piece) { text += piece; });
  return text;
}

std::vector<std::string> signals_table_header(
    const std::vector<std::string>& fingers) {
  return signal_header({"t"}, fingers);
}

std::string signals_table_csv(const SessionSeries& series) {
  CsvWriter csv(signals_table_header(series.fingers));
  for (const SeriesRow& row : series.signals) {
    csv.cell(row.t);
    signal_cells(csv, row);
  }
  return csv.text();
}

}  // namespace pushlab
