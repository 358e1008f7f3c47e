#include "pushlab/synth/h264_writer.h"

#include <fmt/format.h>

#include <stdexcept>
#include <utility>

#include "pushlab/io/output_dir.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/opt.h>
}

namespace pushlab {
namespace {

std::string av_message(int code) {
  char buffer[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(code, buffer, sizeof buffer);
  return buffer;
}

}  // namespace

struct H264Writer::State {
  std::string path;
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  int64_t next_pts = 0;
  bool header_written = false;
  bool closed = false;

  void check(int code, const char* what) const {
    if (code < 0) {
      throw std::runtime_error(
          fmt::format("{}: {}: {}", path, what, av_message(code)));
    }
  }
  // A failure to write the file (a full disk): the output is at fault.
  void check_written(int code, const char* what) const {
    if (code < 0) {
      throw OutputError(fmt::format("{}: cannot write ({}: {})", path, what,
                                    av_message(code)));
    }
  }

  // Sends one frame (or nullptr to flush) and writes what comes out.
  void encode(AVFrame* f) {
    check(avcodec_send_frame(codec, f), "encoding a frame");
    while (true) {
      const int r = avcodec_receive_packet(codec, packet);
      if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
      check(r, "encoding a frame");
      // One frame per tick of the codec's time base. Without a duration the
      // MP4 edit list ends at the last frame's start and players drop it.
      if (packet->duration == 0) packet->duration = 1;
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      check_written(av_interleaved_write_frame(format, packet),
                    "writing a packet");
    }
  }

  ~State() {
    av_frame_free(&frame);
    av_packet_free(&packet);
    avcodec_free_context(&codec);
    if (format) {
      if (format->pb) avio_closep(&format->pb);
      avformat_free_context(format);
    }
  }
};

namespace {

void open_encoder(H264Writer::State& s, const std::string& path, int width,
                  int height, double fps, int crf) {
  s.path = path;
  av_log_set_level(AV_LOG_ERROR);  // x264's statistics are not for users
  if (width % 2 || height % 2) {
    throw std::invalid_argument(fmt::format(
        "{}: H.264 needs an even frame size, got {}x{}", path, width, height));
  }
  s.check(
      avformat_alloc_output_context2(&s.format, nullptr, "mp4", path.c_str()),
      "creating the MP4 container");
  s.format->flags |= AVFMT_FLAG_BITEXACT;
  const AVCodec* encoder = avcodec_find_encoder_by_name("libx264");
  if (!encoder) encoder = avcodec_find_encoder(AV_CODEC_ID_H264);
  if (!encoder)
    throw std::runtime_error(path + ": no H.264 encoder in libavcodec");
  s.codec = avcodec_alloc_context3(encoder);
  s.codec->width = width;
  s.codec->height = height;
  const AVRational rate = av_d2q(fps, 100000);
  s.codec->time_base = av_inv_q(rate);
  s.codec->framerate = rate;
  // Full-range luma: the grey levels go through unchanged (limited range
  // would squeeze 0..255 into 16..235 and lose levels).
  s.codec->pix_fmt = AV_PIX_FMT_YUVJ420P;
  s.codec->color_range = AVCOL_RANGE_JPEG;
  s.codec->gop_size = 60;
  s.codec->thread_count = 1;
  s.codec->flags |= AV_CODEC_FLAG_BITEXACT;
  if (s.format->oformat->flags & AVFMT_GLOBALHEADER) {
    s.codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  }
  av_opt_set(s.codec->priv_data, "preset", "veryfast", 0);
  av_opt_set(s.codec->priv_data, "crf", std::to_string(crf).c_str(), 0);
  s.check(avcodec_open2(s.codec, encoder, nullptr), "opening the encoder");
  s.stream = avformat_new_stream(s.format, nullptr);
  if (!s.stream) throw std::runtime_error(path + ": cannot add a video stream");
  s.stream->time_base = s.codec->time_base;
  s.check(avcodec_parameters_from_context(s.stream->codecpar, s.codec),
          "setting the stream parameters");
  s.check_written(avio_open(&s.format->pb, path.c_str(), AVIO_FLAG_WRITE),
                  "opening the file");
  s.check_written(avformat_write_header(s.format, nullptr),
                  "writing the header");
  s.header_written = true;
  s.frame = av_frame_alloc();
  s.packet = av_packet_alloc();
  s.frame->format = AV_PIX_FMT_YUVJ420P;
  s.frame->width = width;
  s.frame->height = height;
  s.check(av_frame_get_buffer(s.frame, 0), "allocating a frame");
}

void encode_image(H264Writer::State& s, const cv::Mat1b& image) {
  if (image.cols != s.codec->width || image.rows != s.codec->height) {
    throw std::invalid_argument(s.path + ": frame size differs from the video");
  }
  s.check(av_frame_make_writable(s.frame), "preparing a frame");
  // Grey is luma only: chroma planes are neutral.
  for (int y = 0; y < image.rows; ++y) {
    std::memcpy(s.frame->data[0] + y * s.frame->linesize[0], image.ptr(y),
                image.cols);
  }
  for (int plane = 1; plane <= 2; ++plane) {
    for (int y = 0; y < image.rows / 2; ++y) {
      std::memset(s.frame->data[plane] + y * s.frame->linesize[plane], 128,
                  image.cols / 2);
    }
  }
  s.frame->pts = s.next_pts++;
  s.encode(s.frame);
}

void finish_encoder(H264Writer::State& s) {
  if (s.closed || !s.header_written) return;
  s.closed = true;
  s.encode(nullptr);
  s.check_written(av_write_trailer(s.format), "writing the trailer");
}

}  // namespace

// Every libavcodec/libx264 call runs on this one thread: x264 encoding the
// same frames from whichever pool thread delivered them gave different bytes
// about once in 300 sessions (measured; the rendered frames were equal).
H264Writer::H264Writer(const std::string& path, int width, int height,
                       double fps, int crf)
    : state_(std::make_unique<State>()) {
  bool ready = false;
  worker_ = std::thread([this, path, width, height, fps, crf, &ready] {
    bool opened = true;
    try {
      open_encoder(*state_, path, width, height, fps, crf);
    } catch (...) {
      std::lock_guard lock(mutex_);
      error_ = std::current_exception();
      opened = false;
    }
    {
      std::lock_guard lock(mutex_);
      ready = true;
    }
    changed_.notify_all();
    if (opened) run();
  });
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return ready; });
  if (error_) {
    lock.unlock();
    join();
    std::rethrow_exception(error_);
  }
}

H264Writer::~H264Writer() {
  try {
    close();
  } catch (...) {
    // Destruction after an error elsewhere: the staged file is discarded.
  }
}

void H264Writer::run() {
  while (true) {
    cv::Mat1b image;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [&] { return !queue_.empty() || closing_; });
      if (error_) return;
      if (queue_.empty()) break;  // closing, all written
      image = std::move(queue_.front());
      queue_.pop_front();
    }
    changed_.notify_all();
    try {
      encode_image(*state_, image);
    } catch (...) {
      std::lock_guard lock(mutex_);
      error_ = std::current_exception();
      queue_.clear();
      changed_.notify_all();
      return;
    }
  }
  try {
    finish_encoder(*state_);
  } catch (...) {
    std::lock_guard lock(mutex_);
    error_ = std::current_exception();
  }
}

void H264Writer::write(const cv::Mat1b& image) {
  std::unique_lock lock(mutex_);
  // A few frames in flight: rendering and encoding overlap, memory stays
  // bounded.
  changed_.wait(lock, [&] { return queue_.size() < 4 || error_; });
  if (error_) std::rethrow_exception(error_);
  queue_.push_back(image.clone());
  lock.unlock();
  changed_.notify_all();
}

void H264Writer::join() {
  if (worker_.joinable()) worker_.join();
}

void H264Writer::close() {
  {
    std::lock_guard lock(mutex_);
    closing_ = true;
  }
  changed_.notify_all();
  join();
  if (error_) std::rethrow_exception(error_);
}

}  // namespace pushlab
