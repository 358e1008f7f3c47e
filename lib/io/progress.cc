#include "pushlab/io/progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace pushlab {

Progress::Progress(std::string label, long total, bool enabled)
    : label_(std::move(label)),
      total_(std::max(total, 1L)),
      enabled_(enabled && ::isatty(STDERR_FILENO)),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() { finish(); }

void Progress::update(long done) {
  if (!enabled_ || finished_) return;
  done_ = done;
  const auto now = std::chrono::steady_clock::now();
  if (done < total_ && now - last_draw_ < std::chrono::milliseconds(200))
    return;
  last_draw_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double fraction = std::min(1.0, static_cast<double>(done) / total_);
  const int width = 30;
  const int filled = static_cast<int>(fraction * width);
  std::string bar(filled, '#');
  bar.resize(width, '.');
  const double rate = elapsed > 0 ? done / elapsed : 0;
  const double eta = rate > 0 ? (total_ - done) / rate : 0;
  std::fprintf(stderr, "\r%s [%s] %3.0f%%  %ld/%ld  %.1f/s  ETA %s   ",
               label_.c_str(), bar.c_str(), 100 * fraction, done, total_, rate,
               fmt::format("{}:{:02}", static_cast<int>(eta) / 60,
                           static_cast<int>(eta) % 60)
                   .c_str());
  std::fflush(stderr);
}

void Progress::message(const std::string& line) {
  if (!enabled_ || finished_) {
    std::fprintf(stderr, "%s\n", line.c_str());
    return;
  }
  std::fprintf(stderr, "\r\033[K%s\n", line.c_str());
  last_draw_ = start_;  // redraw now
  update(done_);
}

void Progress::finish() {
  if (!enabled_ || finished_) return;
  update(total_);
  std::fprintf(stderr, "\n");
  finished_ = true;
}

}  // namespace pushlab
