#include "pushlab/io/luma_decoder.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/pixdesc.h>
}

#include <array>
#include <cmath>
#include <cstring>

namespace pushlab {
namespace {

// Plane 0 holds 8-bit luma, one byte per pixel (planar or semi-planar YUV,
// grey); packed, RGB, palette and high-bit-depth formats do not.
bool has_luma_plane(int format) {
  const AVPixFmtDescriptor* d =
      av_pix_fmt_desc_get(static_cast<AVPixelFormat>(format));
  if (d == nullptr || d->nb_components < 1) return false;
  if (d->flags & (AV_PIX_FMT_FLAG_RGB | AV_PIX_FMT_FLAG_PAL |
                  AV_PIX_FMT_FLAG_BITSTREAM | AV_PIX_FMT_FLAG_HWACCEL)) {
    return false;
  }
  return d->comp[0].plane == 0 && d->comp[0].depth == 8 &&
         d->comp[0].step == 1 && d->comp[0].offset == 0 &&
         d->comp[0].shift == 0;
}

bool is_full_range(const AVFrame& f) {
  switch (f.format) {
    case AV_PIX_FMT_YUVJ420P:
    case AV_PIX_FMT_YUVJ422P:
    case AV_PIX_FMT_YUVJ444P:
    case AV_PIX_FMT_YUVJ440P:
    case AV_PIX_FMT_YUVJ411P:
    case AV_PIX_FMT_GRAY8:
      return true;
    default:
      return f.color_range == AVCOL_RANGE_JPEG;
  }
}

// Limited-range luma 16..235 to 0..255, rounded, as swscale does it.
const std::array<uint8_t, 256>& limited_to_full() {
  static const std::array<uint8_t, 256> table = [] {
    std::array<uint8_t, 256> t{};
    for (int y = 0; y < 256; ++y) {
      const double v = std::round((y - 16) * 255.0 / 219.0);
      t[y] = static_cast<uint8_t>(std::clamp(v, 0.0, 255.0));
    }
    return t;
  }();
  return table;
}

// Frames per second as the container announces them (average, else the
// base rate that represents every timestamp); 0 when it does not.
double container_frame_rate(const AVStream& stream) {
  for (const AVRational rate : {stream.avg_frame_rate, stream.r_frame_rate}) {
    if (rate.num > 0 && rate.den > 0) return av_q2d(rate);
  }
  return 0;
}

// Seconds after the stream's start of a decoded frame, from its
// presentation timestamp (libav's best guess when only dts is known).
std::optional<double> frame_time_s(const AVStream& stream,
                                   const AVFrame& frame) {
  const int64_t pts = frame.best_effort_timestamp;
  if (pts == AV_NOPTS_VALUE) return std::nullopt;
  const int64_t start =
      stream.start_time == AV_NOPTS_VALUE ? 0 : stream.start_time;
  return static_cast<double>(pts - start) * av_q2d(stream.time_base);
}

// Where the container has an index (AVI's idx1, MP4's sample table), a
// packet's decoding time comes from its index entry: AVI's demuxer counts
// the packets it finds, so a damaged chunk it skips would shift every later
// frame one frame earlier. cursor: the entry after the last match (packets
// come in file order).
void time_from_index(AVStream& stream, AVPacket& packet, int& cursor) {
  // A packet's data follows its chunk header (8 bytes in AVI).
  constexpr int64_t kMaxHeader = 16;
  const int entries = avformat_index_get_entries_count(&stream);
  if (packet.pos < 0 || packet.dts == AV_NOPTS_VALUE) return;
  while (cursor < entries &&
         avformat_index_get_entry(&stream, cursor)->pos + kMaxHeader <
             packet.pos) {
    ++cursor;
  }
  if (cursor >= entries) return;
  const AVIndexEntry* e = avformat_index_get_entry(&stream, cursor);
  if (e->pos > packet.pos) return;  // not indexed
  ++cursor;
  const int64_t shift = e->timestamp - packet.dts;
  if (shift == 0) return;
  packet.dts += shift;
  if (packet.pts != AV_NOPTS_VALUE) packet.pts += shift;
}

}  // namespace

struct LumaDecoder::State {
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  int stream = -1;
  int index_cursor = 0;  // time_from_index
  bool flushing = false;
  bool ended = false;

  ~State() {
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&codec);
    if (format != nullptr) avformat_close_input(&format);
  }
};

LumaDecoder::~LumaDecoder() = default;

std::unique_ptr<LumaDecoder> LumaDecoder::open(const std::string& path,
                                               int threads) {
  std::unique_ptr<LumaDecoder> d(new LumaDecoder);
  d->state_ = std::make_unique<State>();
  State& s = *d->state_;
  av_log_set_level(AV_LOG_QUIET);  // our errors say what matters
  if (avformat_open_input(&s.format, path.c_str(), nullptr, nullptr) < 0) {
    return nullptr;
  }
  if (avformat_find_stream_info(s.format, nullptr) < 0) return nullptr;
  const AVCodec* codec = nullptr;
  s.stream =
      av_find_best_stream(s.format, AVMEDIA_TYPE_VIDEO, -1, -1, &codec, 0);
  if (s.stream < 0 || codec == nullptr) return nullptr;
  AVStream* stream = s.format->streams[s.stream];
  if (!has_luma_plane(stream->codecpar->format)) return nullptr;
  s.codec = avcodec_alloc_context3(codec);
  if (s.codec == nullptr ||
      avcodec_parameters_to_context(s.codec, stream->codecpar) < 0) {
    return nullptr;
  }
  s.codec->thread_count = std::max(1, threads);
  s.codec->thread_type = FF_THREAD_FRAME | FF_THREAD_SLICE;
  if (avcodec_open2(s.codec, codec, nullptr) < 0) return nullptr;
  s.frame = av_frame_alloc();
  s.packet = av_packet_alloc();
  if (s.frame == nullptr || s.packet == nullptr) return nullptr;
  d->frame_rate_ = container_frame_rate(*stream);
  d->width_ = stream->codecpar->width;
  d->height_ = stream->codecpar->height;
  if (d->width_ <= 0 || d->height_ <= 0) return nullptr;
  // As OpenCV counts: the stream's frame count, else duration x rate.
  if (stream->nb_frames > 0) {
    d->count_hint_ = static_cast<long>(stream->nb_frames);
  } else {
    const AVRational rate = stream->avg_frame_rate;
    double seconds = 0;
    if (stream->duration > 0) {
      seconds =
          static_cast<double>(stream->duration) * av_q2d(stream->time_base);
    } else if (s.format->duration > 0) {
      seconds = static_cast<double>(s.format->duration) / AV_TIME_BASE;
    }
    if (seconds > 0 && rate.num > 0 && rate.den > 0) {
      d->count_hint_ = std::lround(seconds * av_q2d(rate));
    }
  }
  return d;
}

bool LumaDecoder::next(cv::Mat1b* luma, bool decode,
                       std::shared_ptr<const void>* owner) {
  State& s = *state_;
  if (s.ended) return false;
  // Corrupt packets are skipped, as players do; a decoder that produces
  // nothing but errors ends the video.
  int errors = 0;
  constexpr int kMaxConsecutiveErrors = 64;
  while (true) {
    const int received = avcodec_receive_frame(s.codec, s.frame);
    if (received == 0) break;
    if (received == AVERROR_EOF || s.flushing) {
      s.ended = true;
      return false;
    }
    if (received != AVERROR(EAGAIN)) {
      if (++errors > kMaxConsecutiveErrors) {
        s.ended = true;
        return false;
      }
      continue;
    }
    if (av_read_frame(s.format, s.packet) < 0) {
      avcodec_send_packet(s.codec, nullptr);  // drain the threads
      s.flushing = true;
      // Frames still in the decoder come out before AVERROR_EOF.
      const int r = avcodec_receive_frame(s.codec, s.frame);
      if (r == 0) break;
      s.ended = true;
      return false;
    }
    if (s.packet->stream_index == s.stream) {
      time_from_index(*s.format->streams[s.stream], *s.packet, s.index_cursor);
      if (avcodec_send_packet(s.codec, s.packet) < 0 &&
          ++errors > kMaxConsecutiveErrors) {
        av_packet_unref(s.packet);
        s.ended = true;
        return false;
      }
    }
    av_packet_unref(s.packet);
  }
  const AVFrame& f = *s.frame;
  // A frame of another size or format is corrupt data: the end of what
  // decodes.
  if (f.width != width_ || f.height != height_ || !has_luma_plane(f.format)) {
    av_frame_unref(s.frame);
    s.ended = true;
    return false;
  }
  time_s_ = frame_time_s(*s.format->streams[s.stream], f);
  inter_coded_ =
      f.pict_type == AV_PICTURE_TYPE_P || f.pict_type == AV_PICTURE_TYPE_B ||
      f.pict_type == AV_PICTURE_TYPE_S || f.pict_type == AV_PICTURE_TYPE_SP ||
      f.pict_type == AV_PICTURE_TYPE_BI;
  if (owner != nullptr) owner->reset();
  const bool full = is_full_range(f);
  if (decode && luma != nullptr && owner != nullptr && full) {
    AVFrame* kept = av_frame_clone(s.frame);  // a new reference, no copy
    if (kept != nullptr) {
      *owner = std::shared_ptr<const void>(kept, [](const void* p) {
        AVFrame* frame = static_cast<AVFrame*>(const_cast<void*>(p));
        av_frame_free(&frame);
      });
      *luma = cv::Mat1b(height_, width_, kept->data[0],
                        static_cast<size_t>(kept->linesize[0]));
      av_frame_unref(s.frame);
      return true;
    }
  }
  if (decode && luma != nullptr) {
    luma->create(height_, width_);
    const auto& table = limited_to_full();
    for (int y = 0; y < height_; ++y) {
      const uint8_t* in = f.data[0] + static_cast<ptrdiff_t>(y) * f.linesize[0];
      uint8_t* out = luma->ptr(y);
      if (full) {
        std::memcpy(out, in, static_cast<size_t>(width_));
      } else {
        for (int x = 0; x < width_; ++x) out[x] = table[in[x]];
      }
    }
  }
  av_frame_unref(s.frame);
  return true;
}

}  // namespace pushlab
