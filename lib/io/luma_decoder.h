#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

namespace pushlab {

// Decodes a video file's frames straight to their luma plane with libav:
// the tag tracker needs grey levels, and the YUV -> BGR -> grey round trip
// of cv::VideoCapture costs as much as the decoding. Limited-range luma
// (16..235) is expanded to 0..255 as a colour conversion would; 9-16-bit
// luma (10-bit video) is scaled to 8 bits.
class LumaDecoder {
 public:
  // Nullptr when the file cannot be opened, has no video stream, or its
  // pixel format has no luma plane (the caller falls back to OpenCV).
  // threads: decoder threads (frame and slice threading), >= 1.
  static std::unique_ptr<LumaDecoder> open(const std::string& path,
                                           int threads);
  ~LumaDecoder();
  LumaDecoder(const LumaDecoder&) = delete;
  LumaDecoder& operator=(const LumaDecoder&) = delete;

  // The next frame's luma; false at the end of what decodes. decode false:
  // the frame is decoded (to find corrupt data) but not copied out. With
  // owner, full-range luma is not copied: *luma points into the decoder's
  // reference-counted buffer, which *owner keeps alive (a 1280x720 copy
  // per frame was 7 % of the decoding thread's time).
  bool next(cv::Mat1b* luma, bool decode = true,
            std::shared_ptr<const void>* owner = nullptr);

  // Frames the decoder made with errors that next() left out before the
  // frame it returned (or before the end), and that have no timestamp to
  // leave a gap in the numbering by.
  int damaged_untimed() const { return damaged_untimed_; }
  // All frames left out so far as made with errors or predicted from such
  // (next()).
  long damaged() const { return damaged_; }
  // Whether the video ended while frames were being left out (no clean
  // intra frame after the damage).
  bool damage_to_end() const;

  // Whether the frame next() returned was predicted from other frames (a
  // P or B frame of H.264, say) rather than coded on its own.
  bool inter_coded() const { return inter_coded_; }

  // The container's presentation time of the frame next() returned, in
  // seconds after the stream's start; nullopt when it has none.
  std::optional<double> time_s() const { return time_s_; }
  // The container's frame rate (frames per second); 0 when not announced.
  double frame_rate() const { return frame_rate_; }

  // The display rotation the container asks for (degrees counter-clockwise,
  // 0 when none); the frames are returned as stored, unrotated.
  double rotation_deg() const { return rotation_deg_; }

  int width() const { return width_; }
  int height() const { return height_; }
  // Frames the container announces (stream count, else duration x rate).
  std::optional<long> frame_count_hint() const { return count_hint_; }

 private:
  LumaDecoder() = default;
  // The next frame out of the decoder into state_->frame; false at the end.
  bool receive();
  struct State;
  std::unique_ptr<State> state_;
  int width_ = 0;
  int height_ = 0;
  bool inter_coded_ = false;
  int damaged_untimed_ = 0;
  long damaged_ = 0;
  std::optional<double> time_s_;
  double frame_rate_ = 0;
  double rotation_deg_ = 0;
  std::optional<long> count_hint_;
};

// Why libav cannot give a file's frames, where it can tell: "the file holds
// no video stream", "the video stream holds no frames"; empty otherwise.
std::string why_no_frames(const std::string& path);

}  // namespace pushlab
