#pragma once

// session.yaml biotac.columns against the header of a CSV-form BioTac log
// (docs/session-format.md, biotac.columns).

#include <string>
#include <vector>

#include "pushlab/io/biotac_log.h"
#include "pushlab/io/input_error.h"

namespace pushlab {

// What a biotac.columns key names: "t", or <finger>_<field> with field pdc,
// tdc, tac (one column each), pac (one column or a numbered family) or e
// (the electrodes, a numbered family).
struct BiotacKey {
  enum class Kind { kUnknown, kTime, kPdc, kScalar, kFamily };
  Kind kind = Kind::kUnknown;
  std::string finger;
  // A family's native numbering starts here: pac0.. (the message's pac
  // array), e1.. (the electrodes as <finger>_e1..e19).
  int first_number = 0;
  bool pattern_required = false;  // e: only a pattern makes sense
};
BiotacKey parse_biotac_key(const std::string& key);
// The keys parse_biotac_key knows, for "allowed here" messages.
std::string biotac_keys_allowed();

// What a CSV log's columns become: the time column, and per other read
// column its native name; `pdc_finger` is set for a finger's PDC.
struct BiotacColumnPlan {
  struct Target {
    int column = 0;
    std::string name;        // native name: "ff_pdc", "ff_pac3", or as in file
    std::string pdc_finger;  // "ff" for ff_pdc, else empty
  };
  int time_column = -1;
  std::vector<Target> targets;
};

// Applies options.columns to `header` (the named columns of `file`, on line
// `header_line`): columns a key maps take its native name, every other keeps
// its own. Each problem (a column not in the file, one column mapped twice,
// no time, no PDC of `push_finger`, ...) goes to `problems`, with the likely
// fix when the file's names suggest one.
BiotacColumnPlan plan_biotac_columns(const std::vector<std::string>& header,
                                     const std::string& file, long header_line,
                                     const std::string& push_finger,
                                     const BiotacReadOptions& options,
                                     InputProblems& problems);

// Guesses from a header of foreign names which column is the time, which the
// PDC and which the numbered families; "" where nothing looks like it.
struct BiotacColumnGuess {
  std::string time;  // "timestamp"
  std::string pdc;   // "pdc"
  std::string tdc;   // "tdc"
  std::string tac;   // "tac"
  std::string pac;   // "pac*"
  std::string e;     // "ele*"
  std::string unit;  // "ms" when the time's name says so
};
BiotacColumnGuess guess_biotac_columns(const std::vector<std::string>& header);
// The guess as a session.yaml line for `finger`:
// "biotac: {columns: {t: timestamp, ff_pdc: pdc, ...}}".
std::string biotac_columns_yaml(const BiotacColumnGuess& guess,
                                const std::string& finger);

}  // namespace pushlab
