#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pushlab/io/bag_streams.h"
#include "pushlab/io/frame_numbering.h"
#include "pushlab/io/session_manifest.h"

namespace pushlab {

// One decoded frame on the session clock.
struct Frame {
  // The frame's number in the recording: by the container's timestamps
  // where it has them, so frames lost to damage leave a gap (a bag's and an
  // untimed video's frames are numbered as read).
  long index = 0;
  double t = 0;
  cv::Mat image;  // CV_8UC1 when VideoSourceOptions::gray, else BGR
  // Predicted from other frames by the video codec (P/B frames); false for
  // intra-coded frames, images and frames whose coding is not known.
  bool inter_coded = false;
  // Keeps image's pixels alive when they are a decoder's buffer (image
  // then does not own them): release both together.
  std::shared_ptr<const void> pixels_owner;
};

struct VideoSourceOptions {
  bool gray = true;  // what the tag tracker wants
  // Video files: only step through the frames (grab, no conversion), for
  // counting frames and checking timestamps. Images are always decoded.
  bool decode = true;
  // libav decoder threads for video files (frame threading).
  int decoder_threads = 1;
};

// Streams the session's frames from a video file (libav straight to luma,
// else the OpenCV FFmpeg backend) or
// a directory of PNG/JPEG images sorted by name, one at a time; never holds
// more than the current frame. Frame i (Frame::index) has the time
// video.timestamps gives it (`frame,t`) or t_i = start_time + i / fps.
// Frames that do not decode (corrupt data, an unreadable image) are counted
// as lost, not renumbered.
class VideoSource {
 public:
  // Opens and decodes the first frame (for its size); throws InputError
  // naming the file when nothing can be decoded.
  VideoSource(const std::string& session_dir, const SessionManifest& manifest,
              const VideoSourceOptions& options = {});
  ~VideoSource();
  VideoSource(const VideoSource&) = delete;
  VideoSource& operator=(const VideoSource&) = delete;

  // The next frame; false at the end. Throws InputError when the timestamps
  // file has fewer rows than the video has frames, or more rows although the
  // video ended normally.
  bool read(Frame& frame);

  int width() const { return width_; }
  int height() const { return height_; }
  // Frames the container announces (image count for a directory).
  std::optional<long> frame_count_hint() const { return count_hint_; }
  long frames_read() const { return frames_read_; }
  // Decoding failed before the announced end: the caller warns
  // "video.mp4: decoding stopped after N of M frames".
  bool broke_off() const { return broke_off_; }
  // Frames before the last one read that were lost (missing from the
  // container, corrupt, unreadable images), and where.
  long frames_lost() const { return numbering_.lost(); }
  const std::vector<FrameGap>& gaps() const { return numbering_.gaps(); }
  // After the end: one warning per gap (frames, times, count), for frames
  // numbered without timestamps, for decoding that broke off, and for
  // display-rotation metadata (ignored: frames are used as stored, as the
  // camera was calibrated).
  std::vector<std::string> warnings() const;

  bool is_image_dir() const { return image_dir_; }
  // The video file or image directory, as a path.
  const std::string& path() const { return path_; }
  // The timestamps file, or empty when times come from fps.
  const std::string& timestamps_path() const { return timestamps_path_; }
  long timestamp_rows() const { return static_cast<long>(times_.size()); }
  // Time of frame i (from the timestamps file or fps; for a bag, of a
  // frame already read).
  double time_of(long index) const;
  // A bag's last frame time, found by the index without reading the frames
  // between (call before read(); for files, time_of the last frame).
  double last_frame_time();
  // For a bag topic: which clock the times come from, and the lags seen.
  std::optional<StreamClock> bag_clock() const;

 private:
  bool next_image(cv::Mat& image);
  bool read_video(cv::Mat& raw, std::shared_ptr<const void>& owner,
                  Frame& frame);
  std::optional<double> capture_time_s() const;
  void finish();
  long frames_in_recording() const;
  void open_bag(const std::string& session_dir,
                const SessionManifest& manifest);

  std::string path_;
  std::string timestamps_path_;
  bool image_dir_ = false;
  VideoSourceOptions options_;
  std::vector<std::string> images_;
  struct Capture;
  std::unique_ptr<Capture> capture_;
  std::vector<double> times_;
  std::vector<double> bag_times_;  // of the bag frames read so far
  long skipped_ = 0;
  std::optional<StreamClock> bag_clock_;
  long damaged_frames_ = 0;  // LumaDecoder::damaged at the end
  bool damage_to_end_ = false;
  double fps_ = 30;
  double start_time_ = 0;
  int width_ = 0;
  int height_ = 0;
  std::optional<long> count_hint_;
  long frames_read_ = 0;
  double rotation_deg_ = 0;  // the container's display rotation
  FrameNumbering numbering_;
  long index_ = 0;  // of the frame last decoded
  std::vector<std::string> image_warnings_;
  long next_image_ = 0;
  bool broke_off_ = false;
  bool ended_ = false;
  cv::Mat first_;  // decoded in the constructor, handed out first
  bool have_first_ = false;
};

}  // namespace pushlab
