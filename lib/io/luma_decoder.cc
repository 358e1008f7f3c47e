#include "pushlab/io/luma_decoder.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/display.h>
#include <libavutil/pixdesc.h>
}

#include <array>
#include <cmath>
#include <cstring>
#include <vector>

namespace pushlab {
namespace {

// Plane 0 holds luma, one sample per pixel: 8 bits in a byte, or 9-16 bits
// in a little-endian 16-bit word (10-bit H.264/HEVC); packed, RGB, palette
// and big-endian formats do not.
bool has_luma_plane(int format) {
  const AVPixFmtDescriptor* d =
      av_pix_fmt_desc_get(static_cast<AVPixelFormat>(format));
  if (d == nullptr || d->nb_components < 1) return false;
  if (d->flags &
      (AV_PIX_FMT_FLAG_RGB | AV_PIX_FMT_FLAG_PAL | AV_PIX_FMT_FLAG_BITSTREAM |
       AV_PIX_FMT_FLAG_HWACCEL | AV_PIX_FMT_FLAG_BE | AV_PIX_FMT_FLAG_FLOAT)) {
    return false;
  }
  const int depth = d->comp[0].depth;
  const int step = depth == 8 ? 1 : 2;
  return d->comp[0].plane == 0 && depth >= 8 && depth <= 16 &&
         d->comp[0].step == step && d->comp[0].offset == 0 &&
         d->comp[0].shift == 0;
}

int luma_depth(int format) {
  return av_pix_fmt_desc_get(static_cast<AVPixelFormat>(format))->comp[0].depth;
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

// Luma of `depth` bits to 0..255, rounded as swscale does it: limited range
// (16..235 scaled by 2^(depth - 8)) is expanded, full range rescaled.
std::vector<uint8_t> luma_table(int depth, bool full) {
  const int levels = 1 << depth;
  const double scale = static_cast<double>(1 << (depth - 8));
  std::vector<uint8_t> t(static_cast<size_t>(levels));
  for (int y = 0; y < levels; ++y) {
    const double v = full
                         ? std::round(y * 255.0 / (levels - 1))
                         : std::round((y - 16 * scale) * 255.0 / (219 * scale));
    t[static_cast<size_t>(y)] = static_cast<uint8_t>(std::clamp(v, 0.0, 255.0));
  }
  return t;
}

// Plane 0 of f to 8-bit full-range luma through table (luma_table).
void copy_luma(const AVFrame& f, const std::vector<uint8_t>& table,
               bool identity, cv::Mat1b* luma) {
  luma->create(f.height, f.width);
  const bool wide = luma_depth(f.format) > 8;
  for (int y = 0; y < f.height; ++y) {
    const uint8_t* in = f.data[0] + static_cast<ptrdiff_t>(y) * f.linesize[0];
    uint8_t* out = luma->ptr(y);
    if (wide) {
      const auto* in16 = reinterpret_cast<const uint16_t*>(in);
      const size_t top = table.size() - 1;
      for (int x = 0; x < f.width; ++x) {
        out[x] = table[std::min<size_t>(in16[x], top)];
      }
    } else if (identity) {
      std::memcpy(out, in, static_cast<size_t>(f.width));
    } else {
      for (int x = 0; x < f.width; ++x) out[x] = table[in[x]];
    }
  }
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
  int index_cursor = 0;        // time_from_index
  std::vector<uint8_t> table;  // luma_table of table_depth, table_full
  int table_depth = 0;
  bool table_full = false;
  bool flushing = false;
  bool ended = false;
  bool intra_only = false;  // the codec codes every frame on its own
  // Since the last clean intra frame a frame came out with errors: frames
  // predicted from others may rest on its guessed pixels. (A packet that
  // fails is not counted: it fails in decoding order, before frames that
  // do not depend on it come out.)
  bool tainted = false;

  ~State() {
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&codec);
    if (format != nullptr) avformat_close_input(&format);
  }
};

LumaDecoder::~LumaDecoder() = default;

bool LumaDecoder::damage_to_end() const { return state_->tainted; }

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
  const AVCodecDescriptor* descriptor = avcodec_descriptor_get(codec->id);
  s.intra_only =
      descriptor != nullptr && (descriptor->props & AV_CODEC_PROP_INTRA_ONLY);
  s.frame = av_frame_alloc();
  s.packet = av_packet_alloc();
  if (s.frame == nullptr || s.packet == nullptr) return nullptr;
  d->frame_rate_ = container_frame_rate(*stream);
  const uint8_t* matrix =
      av_stream_get_side_data(stream, AV_PKT_DATA_DISPLAYMATRIX, nullptr);
  if (matrix != nullptr) {
    const double r =
        av_display_rotation_get(reinterpret_cast<const int32_t*>(matrix));
    if (std::isfinite(r)) d->rotation_deg_ = r == 0 ? 0 : r;  // no -0
  }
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

bool LumaDecoder::receive() {
  State& s = *state_;
  if (s.ended) return false;
  // Corrupt packets are skipped, as players do; a decoder that produces
  // nothing but errors ends the video.
  int errors = 0;
  constexpr int kMaxConsecutiveErrors = 64;
  while (true) {
    const int received = avcodec_receive_frame(s.codec, s.frame);
    if (received == 0) return true;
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
      if (avcodec_receive_frame(s.codec, s.frame) == 0) return true;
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
}

bool LumaDecoder::next(cv::Mat1b* luma, bool decode,
                       std::shared_ptr<const void>* owner) {
  State& s = *state_;
  damaged_untimed_ = 0;
  // A frame the decoder reports as made with errors (macroblocks concealed,
  // references missing) holds pixels it guessed, and so may every frame
  // after it up to the next intra frame, predicted from it: on them a tag gives
  // poses degrees off that look right (measured: 1-3 deg on H.264 B-frames
  // after 20 kB of damage). They are left out as lost frames; their timestamps
  // make the gap, and those without one are counted for the caller. However
  // many they are (a GOP may be 250 frames and more), they never end the
  // video: each is a frame decoded, the end is the decoder's. Those left
  // out since the last frame returned, timed or not, are counted for the
  // caller at the end: no later frame's timestamp makes their gap.
  int pending = 0;
  while (true) {
    if (!receive()) {
      damaged_untimed_ = pending;
      return false;
    }
    const AVFrame& f = *s.frame;
    const bool errors =
        f.decode_error_flags != 0 || (f.flags & AV_FRAME_FLAG_CORRUPT) != 0;
    const bool intra =
        s.intra_only || f.key_frame || f.pict_type == AV_PICTURE_TYPE_I;
    if (errors) {
      s.tainted = true;
    } else if (intra) {
      s.tainted = false;
    }
    if (!s.tainted) break;
    ++damaged_;
    ++pending;
    if (!frame_time_s(*s.format->streams[s.stream], f)) ++damaged_untimed_;
    av_frame_unref(s.frame);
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
  if (decode && luma != nullptr && owner != nullptr && full &&
      luma_depth(f.format) == 8) {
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
    const int depth = luma_depth(f.format);
    if (s.table.empty() || s.table_depth != depth || s.table_full != full) {
      s.table = luma_table(depth, full);
      s.table_depth = depth;
      s.table_full = full;
    }
    copy_luma(f, s.table, full && depth == 8, luma);
  }
  av_frame_unref(s.frame);
  return true;
}

std::string why_no_frames(const std::string& path) {
  AVFormatContext* format = nullptr;
  if (avformat_open_input(&format, path.c_str(), nullptr, nullptr) < 0) {
    return {};
  }
  std::string why;
  if (avformat_find_stream_info(format, nullptr) >= 0) {
    const int v =
        av_find_best_stream(format, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
    if (v == AVERROR_STREAM_NOT_FOUND) {
      why = "the file holds no video stream";
    } else if (v >= 0 && format->streams[v]->nb_frames == 0 &&
               format->streams[v]->duration <= 0 && format->duration <= 0) {
      why = "the video stream holds no frames";
    }
  }
  avformat_close_input(&format);
  return why;
}

}  // namespace pushlab
