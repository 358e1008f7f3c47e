#pragma once

#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>

#include "pushlab/io/video_source.h"

namespace pushlab {

// Reads a VideoSource's frames on a thread of its own, up to capacity frames
// ahead of the consumer. Decoding is the one serial stage of re-tracking;
// on its own thread it runs without pause while every other thread detects
// and refines, and one decoder thread costs less CPU than libav's frame
// threading (which pays ~20 % for its synchronisation).
class ReadAhead {
 public:
  ReadAhead(VideoSource& source, size_t capacity);
  // Stops the reader (it may be waiting for room) and joins it.
  ~ReadAhead();
  ReadAhead(const ReadAhead&) = delete;
  ReadAhead& operator=(const ReadAhead&) = delete;

  // The next frame, false at the end; rethrows what the reader threw
  // (InputError for bad timestamps) once the frames before it are taken.
  bool next(Frame& frame);
  // CPU time the reader thread spent decoding (s), once next() returned
  // false.
  double decode_cpu_s() const { return decode_cpu_s_; }

 private:
  void read_all();

  VideoSource& source_;
  size_t capacity_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Frame> frames_;
  bool ended_ = false;
  bool stop_ = false;
  std::exception_ptr error_;
  double decode_cpu_s_ = 0;  // under mutex_ until ended_
  std::thread reader_;
};

}  // namespace pushlab
