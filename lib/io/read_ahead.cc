#include "pushlab/io/read_ahead.h"

#include <algorithm>

#include "pushlab/io/thread_cpu.h"

namespace pushlab {

ReadAhead::ReadAhead(VideoSource& source, size_t capacity)
    : source_(source),
      capacity_(std::max<size_t>(1, capacity)),
      reader_([this] { read_all(); }) {}

ReadAhead::~ReadAhead() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  reader_.join();
}

void ReadAhead::read_all() {
  try {
    while (true) {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        changed_.wait(lock,
                      [this] { return stop_ || frames_.size() < capacity_; });
        if (stop_) return;
      }
      Frame frame;
      const double cpu = thread_cpu_seconds();
      const bool more = source_.read(frame);
      const double used = thread_cpu_seconds() - cpu;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        decode_cpu_s_ += used;
        if (more) {
          frames_.push_back(std::move(frame));
        } else {
          ended_ = true;
        }
      }
      changed_.notify_all();
      if (!more) return;
    }
  } catch (...) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = std::current_exception();
      ended_ = true;
    }
    changed_.notify_all();
  }
}

bool ReadAhead::next(Frame& frame) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return ended_ || !frames_.empty(); });
  if (!frames_.empty()) {
    frame = std::move(frames_.front());
    frames_.pop_front();
    lock.unlock();
    changed_.notify_all();
    return true;
  }
  if (error_) std::rethrow_exception(error_);
  return false;
}

}  // namespace pushlab
