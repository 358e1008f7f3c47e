#pragma once

#include <optional>
#include <string>
#include <vector>

#include "pushlab/io/csv_reader.h"

namespace pushlab {

// One row of extract's fingers.csv (docs/cli.md): one finger in one push,
// with its zeroed PDC at its peak in window_s (missing when the window has
// a gap or lies outside the log, never zero).
struct FingerPeakRow {
  long line = 0;  // line in the file, for messages
  std::string session;
  long long push_id = 0;
  std::string finger;  // th ff mf rf lf
  std::string role;    // push spring other
  std::optional<double> pdc_peak, t_peak;
};

struct FingerPeakTable {
  std::string file;
  std::vector<FingerPeakRow> rows;
};

// Columns found by name: session, push_id, finger, role and pdc_peak are
// required, t_peak read when present. Throws InputError naming the file,
// line and column of a bad cell, an unknown finger or role, or a finger
// given twice for one (session, push_id).
FingerPeakTable read_finger_peaks(const CsvTable& table);
FingerPeakTable read_finger_peaks(const std::string& path);

}  // namespace pushlab
