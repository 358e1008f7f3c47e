#pragma once

#include <chrono>
#include <string>

namespace pushlab {

// A one-line progress bar with rate and ETA on stderr, drawn only when
// stderr is a terminal (and not with --quiet); silent in logs and CI.
class Progress {
 public:
  Progress(std::string label, long total, bool enabled = true);
  ~Progress();
  void update(long done);
  // A line of its own above the bar (the bar is redrawn below it).
  void message(const std::string& line);
  void finish();

 private:
  std::string label_;
  long total_;
  bool enabled_;
  bool finished_ = false;
  long done_ = 0;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace pushlab
