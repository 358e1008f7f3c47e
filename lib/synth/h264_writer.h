#pragma once

#include <condition_variable>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <string>
#include <thread>

namespace pushlab {

// Encodes grey frames to an H.264 MP4 with libavcodec/libx264 directly:
// OpenCV's writer lets x264 pick its thread count, and x264's frame threads
// make the bytes depend on timing. One encoder thread and bit-exact muxing
// keep `pushlab synth` deterministic; CRF 20 keeps the tag edges sharp (corner
// error p95 ~0.1 px). Frames are encoded on a thread of the writer's own.
class H264Writer {
 public:
  H264Writer(const std::string& path, int width, int height, double fps,
             int crf = 20);
  ~H264Writer();
  H264Writer(const H264Writer&) = delete;
  H264Writer& operator=(const H264Writer&) = delete;

  // Queues a copy of the frame; throws the encoder's error, if any.
  void write(const cv::Mat1b& frame);
  // Flushes the encoder and writes the trailer; throws on failure.
  void close();

  struct State;

 private:
  void run();  // the encoder thread
  void join();

  std::unique_ptr<State> state_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<cv::Mat1b> queue_;
  bool closing_ = false;
  std::exception_ptr error_;
  std::thread worker_;
};

}  // namespace pushlab
