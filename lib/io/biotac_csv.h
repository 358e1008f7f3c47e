#pragma once

// The parts the BioTac readers share (lib/io/biotac_reader.cc reads the ROS
// form, lib/io/biotac_csv_reader.cc the native and mapped CSV forms).

#include <istream>
#include <optional>
#include <string>
#include <vector>

#include "pushlab/io/biotac_log.h"
#include "pushlab/io/input_error.h"

namespace pushlab {

// A native or mapped CSV log read whole: every problem of the file in one
// InputError.
BiotacLog read_biotac_csv(const std::string& text, const std::string& path,
                          const std::string& push_finger,
                          const BiotacReadOptions& options);

// The same line by line, keeping what options.keep asks for; any problem
// throws InputError at once, to be worded by read_biotac_csv.
BiotacLog read_biotac_csv_stream(std::istream& in, const std::string& path,
                                 const std::string& push_finger,
                                 const BiotacReadOptions& options);

// A time cell counted in 1 / ticks_per_second s as seconds; an integer count
// is split exactly so that epoch nanoseconds keep their digits.
std::optional<double> time_in_seconds(const std::string& text,
                                      long long ticks_per_second);

// Strictly increasing times, at least two of them; lines[i] is the line of
// times[i].
void check_times(const std::vector<double>& times,
                 const std::vector<long>& lines, InputProblems& problems);

}  // namespace pushlab
