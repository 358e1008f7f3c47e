#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace pushlab {

// Frames of the recording that never reached the tracker: first .. first +
// count - 1 by the container's frame numbers.
struct FrameGap {
  long first = 0;
  long count = 0;
};

// Numbers a video's decoded frames by the container's timestamps, so that
// frames lost to damage leave a gap instead of shifting every later frame
// to an earlier time. A frame without a timestamp, or whose timestamp is not
// after the previous frame's, is numbered as decoded (previous + 1).
class FrameNumbering {
 public:
  // rate: the container's frames per second; <= 0 numbers every frame as
  // decoded.
  explicit FrameNumbering(double rate = 0) : rate_(rate) {}

  // The number of the next decoded frame; seconds: its presentation time
  // after the stream's start, nullopt when the container gives none.
  long next(std::optional<double> seconds);
  // The next frame in order, where order is the numbering (images).
  long next_in_order() { return ++last_; }
  // The next `count` frames known to be lost (an unreadable image, frames
  // the decoder made with errors): counted in a gap.
  void skip(long count = 1) {
    if (count <= 0) return;
    add_gap(last_ + 1, count);
    last_ += count;
  }

  const std::vector<FrameGap>& gaps() const { return gaps_; }
  long lost() const;
  // The last number given out; -1 before the first frame.
  long last() const { return last_; }
  // Frames numbered as decoded for want of a usable timestamp.
  long untimed() const { return untimed_; }
  // Frames whose timestamp lies a quarter frame or more off the 1 / rate
  // grid (variable frame rate): numbered by the nearest grid point.
  long off_grid() const { return off_grid_; }
  double rate() const { return rate_; }

 private:
  void add_gap(long first, long count);

  double rate_;
  long last_ = -1;
  long untimed_ = 0;
  long off_grid_ = 0;
  std::vector<FrameGap> gaps_;
};

// The warnings for what FrameNumbering saw in `what` (the video's path):
// each gap (up to 10, then a count) with its frames, times and count; frames
// numbered as decoded; timestamps off the grid. time_of: a frame's session
// time.
std::vector<std::string> numbering_warnings(
    const std::string& what, const FrameNumbering& numbering,
    const std::function<double(long)>& time_of);

}  // namespace pushlab
