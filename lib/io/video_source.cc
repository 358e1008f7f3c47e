#include "pushlab/io/video_source.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "pushlab/io/bag_frames.h"
#include "pushlab/io/csv_reader.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/luma_decoder.h"

namespace fs = std::filesystem;

namespace pushlab {

struct VideoSource::Capture {
  std::unique_ptr<LumaDecoder> luma;  // grey frames of the usual formats
  cv::VideoCapture cap;               // everything else
  std::unique_ptr<BagFrames> bag;     // a bag's image topic
};

namespace {

// OpenCV's own warnings about a broken file would duplicate our message.
class QuietOpenCv {
 public:
  QuietOpenCv()
      : saved_(cv::utils::logging::setLogLevel(
            cv::utils::logging::LOG_LEVEL_SILENT)) {}
  ~QuietOpenCv() { cv::utils::logging::setLogLevel(saved_); }

 private:
  cv::utils::logging::LogLevel saved_;
};

// FFmpeg prints its own decoder errors to stderr; the InputError we raise
// says what matters. OPENCV_FFMPEG_LOGLEVEL set by the user wins.
void quiet_ffmpeg_once() {
  static const bool done = [] {
    ::setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", 0);  // AV_LOG_QUIET
    return true;
  }();
  (void)done;
}

bool is_image_name(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg";
}

// An MP4/MOV (an `ftyp` box first) whose top-level boxes hold no `moov`:
// the index a recorder writes last, missing when it was cut off.
bool mp4_without_moov(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  uint64_t at = 0;
  bool first = true;
  while (true) {
    unsigned char head[16];
    in.seekg(static_cast<std::streamoff>(at));
    if (!in.read(reinterpret_cast<char*>(head), 8)) return !first;
    const std::string type(reinterpret_cast<char*>(head) + 4, 4);
    if (first && type != "ftyp") return false;
    if (type == "moov") return false;
    first = false;
    uint64_t size = 0;
    for (int b = 0; b < 4; ++b) size = size << 8 | head[b];
    if (size == 1) {  // 64-bit size after the type
      if (!in.read(reinterpret_cast<char*>(head) + 8, 8)) return true;
      size = 0;
      for (int b = 8; b < 16; ++b) size = size << 8 | head[b];
    }
    if (size == 0) return true;  // the last box runs to the end
    if (size < 8) return true;   // not a box: no moov found before it
    at += size;
  }
}

// `frame,t`: frame 0, 1, 2, ... and strictly increasing t.
std::vector<double> read_timestamps(const std::string& path) {
  const CsvTable table = read_csv(path);
  const int frame_col = table.require_column("frame");
  const int t_col = table.require_column("t");
  std::vector<double> times;
  times.reserve(table.rows.size());
  for (size_t r = 0; r < table.rows.size(); ++r) {
    const long long frame = table.integer(r, frame_col);
    if (frame != static_cast<long long>(r)) {
      throw_at_line(path, table.line_numbers[r],
                    fmt::format("column 'frame': expected frame {} (one row "
                                "per frame, in order), got {}",
                                r, frame));
    }
    const double t = table.number(r, t_col);
    if (!times.empty() && !(t > times.back())) {
      throw_at_line(path, table.line_numbers[r],
                    fmt::format("column 't': time {} s is not after the "
                                "previous frame's {} s; expected strictly "
                                "increasing times",
                                t, times.back()));
    }
    times.push_back(t);
  }
  if (times.empty()) {
    throw_in_file(path, "no rows: expected one `frame,t` row per frame");
  }
  return times;
}

}  // namespace

VideoSource::VideoSource(const std::string& session_dir,
                         const SessionManifest& manifest,
                         const VideoSourceOptions& options)
    : options_(options),
      fps_(manifest.video.fps),
      start_time_(manifest.video.start_time) {
  if (manifest.video.topic && manifest.bag) {
    open_bag(session_dir, manifest);
    return;
  }
  path_ = (fs::path(session_dir) / manifest.video.file).string();
  if (manifest.video.timestamps) {
    timestamps_path_ =
        (fs::path(session_dir) / *manifest.video.timestamps).string();
    times_ = read_timestamps(timestamps_path_);
  }
  std::error_code ec;
  if (!fs::exists(path_, ec)) {
    throw_in_file(path_, "video not found (session.yaml video.file)");
  }
  cv::Mat first;
  if (fs::is_directory(path_, ec)) {
    image_dir_ = true;
    for (const auto& entry : fs::directory_iterator(path_, ec)) {
      if (entry.is_regular_file() && is_image_name(entry.path())) {
        images_.push_back(entry.path().string());
      }
    }
    std::sort(images_.begin(), images_.end());
    if (images_.empty()) {
      throw_in_file(path_, "no PNG or JPEG images in the frame directory");
    }
    count_hint_ = static_cast<long>(images_.size());
    if (!next_image(first)) {
      throw_in_file(
          path_, fmt::format("none of the {} images decodes", images_.size()));
    }
  } else {
    quiet_ffmpeg_once();
    QuietOpenCv quiet;
    capture_ = std::make_unique<Capture>();
    bool ok = false;
    if (options_.gray) {
      capture_->luma = LumaDecoder::open(path_, options_.decoder_threads);
    }
    if (capture_->luma) {
      ok = true;
    } else {
      try {
        ok = capture_->cap.open(path_, cv::CAP_FFMPEG);
      } catch (const cv::Exception&) {
        ok = false;
      }
    }
    if (!ok || !(capture_->luma || capture_->cap.isOpened())) {
      if (mp4_without_moov(path_)) {
        throw_in_file(path_,
                      "no 'moov' box: the MP4's index, which a recorder "
                      "writes when it stops, is missing (a recording cut "
                      "off?); no frame can be located without it");
      }
      const std::string why = why_no_frames(path_);
      if (!why.empty()) {
        throw_in_file(path_, fmt::format("{}; expected a recording with at "
                                         "least one frame",
                                         why));
      }
      throw_in_file(path_,
                    "cannot open the video (OpenCV FFmpeg backend); expected "
                    "a container/codec FFmpeg decodes (mp4, avi, mkv) or a "
                    "directory of PNG/JPEG frames");
    }
    if (capture_->luma) {
      count_hint_ = capture_->luma->frame_count_hint();
      numbering_ = FrameNumbering(capture_->luma->frame_rate());
      rotation_deg_ = capture_->luma->rotation_deg();
      cv::Mat1b luma;
      ok = capture_->luma->next(&luma);
      numbering_.skip(capture_->luma->damaged_untimed());
      first = luma;
    } else {
      const double count = capture_->cap.get(cv::CAP_PROP_FRAME_COUNT);
      if (count >= 1 && count < 1e9) count_hint_ = static_cast<long>(count);
      numbering_ = FrameNumbering(capture_->cap.get(cv::CAP_PROP_FPS));
      // Frames as stored, as with libav (the calibration is of those).
      capture_->cap.set(cv::CAP_PROP_ORIENTATION_AUTO, 0);
      rotation_deg_ = capture_->cap.get(cv::CAP_PROP_ORIENTATION_META);
      try {
        ok = capture_->cap.read(first) && !first.empty();
      } catch (const cv::Exception&) {
        ok = false;
      }
    }
    if (!ok && capture_->luma && capture_->luma->damaged() > 0) {
      throw_in_file(path_, fmt::format("every one of its {} frames decoded "
                                       "with errors (damaged data the "
                                       "decoder concealed); none is usable",
                                       capture_->luma->damaged()));
    }
    if (!ok) {
      throw_in_file(path_, "the video decodes no frame");
    }
    index_ = numbering_.next(capture_time_s());
  }
  width_ = first.cols;
  height_ = first.rows;
  first_ = first;
  have_first_ = true;
}

void VideoSource::open_bag(const std::string& session_dir,
                           const SessionManifest& manifest) {
  const std::string bag = (fs::path(session_dir) / manifest.bag->file).string();
  std::error_code ec;
  if (!fs::exists(bag, ec)) {
    throw_in_file(bag, "not found (named by session.yaml key 'bag.file')");
  }
  capture_ = std::make_unique<Capture>();
  capture_->bag = std::make_unique<BagFrames>(
      bag, *manifest.video.topic, manifest.bag->time, options_.gray);
  path_ = capture_->bag->where();
  count_hint_ = static_cast<long>(capture_->bag->count());
  double t = 0;
  if (!capture_->bag->next(&first_, &t, true)) {
    throw_in_file(path_, "the topic has no frames");
  }
  bag_times_.push_back(t);
  width_ = first_.cols;
  height_ = first_.rows;
  have_first_ = true;
}

std::optional<StreamClock> VideoSource::bag_clock() const {
  if (!capture_ || !capture_->bag) return bag_clock_;
  return capture_->bag->clock();
}

double VideoSource::last_frame_time() {
  if (!capture_ || !capture_->bag) return time_of(count_hint_.value_or(1) - 1);
  // Step over all but the last frame by the index, then read its time.
  while (static_cast<long>(bag_times_.size()) + skipped_ <
         count_hint_.value_or(1) - 1) {
    if (!capture_->bag->skip()) break;
    ++skipped_;
  }
  cv::Mat none;
  double t = bag_times_.back();
  if (capture_->bag->next(&none, &t, false)) bag_times_.push_back(t);
  return t;
}

VideoSource::~VideoSource() = default;

double VideoSource::time_of(long index) const {
  if (!bag_times_.empty()) return bag_times_.at(static_cast<size_t>(index));
  if (!times_.empty()) return times_.at(static_cast<size_t>(index));
  return start_time_ + static_cast<double>(index) / fps_;
}

// An image that does not decode, or has another size than the first, is a
// lost frame (counted and warned about); its number stays its position.
bool VideoSource::next_image(cv::Mat& image) {
  while (next_image_ < static_cast<long>(images_.size())) {
    const std::string& file = images_[static_cast<size_t>(next_image_++)];
    try {
      image = cv::imread(
          file, options_.gray ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
    } catch (const cv::Exception&) {
      image.release();
    }
    const long n = next_image_ - 1;
    std::string why;
    if (image.empty()) {
      why = "cannot decode the image";
    } else if (width_ > 0 && (image.cols != width_ || image.rows != height_)) {
      why = fmt::format("frame size {}x{} differs from the first frame's {}x{}",
                        image.cols, image.rows, width_, height_);
    } else {
      index_ = numbering_.next_in_order();
      return true;
    }
    numbering_.skip();
    const bool timed = times_.empty() || n < static_cast<long>(times_.size());
    image_warnings_.push_back(fmt::format(
        "{}: {}: frame {}{} lost", file, why, n,
        timed ? fmt::format(" (t {:.3f} s)", time_of(n)) : std::string()));
  }
  return false;
}

// The OpenCV backend's time of the frame just read (0 when FFmpeg has no
// timestamp for it, which FrameNumbering takes as not after the previous).
std::optional<double> VideoSource::capture_time_s() const {
  if (capture_->luma) return capture_->luma->time_s();
  const double ms = capture_->cap.get(cv::CAP_PROP_POS_MSEC);
  if (!std::isfinite(ms)) return std::nullopt;
  return ms / 1000;
}

std::vector<std::string> VideoSource::warnings() const {
  std::vector<std::string> out = image_warnings_;
  if (!image_dir_ && bag_times_.empty()) {
    out = numbering_warnings(path_, numbering_,
                             [this](long i) { return time_of(i); });
  }
  if (damaged_frames_ > 0) {
    out.push_back(fmt::format(
        "{}: {} frames decoded with errors (the decoder concealed damaged "
        "data) or were predicted from such data before the next intra frame; "
        "left out: their pixels are partly the decoder's guesses{}",
        path_, damaged_frames_,
        damage_to_end_ ? " (no intra frame came after the damage: it runs to "
                         "the end of the video)"
                       : ""));
  }
  if (rotation_deg_ != 0 && std::isfinite(rotation_deg_)) {
    out.push_back(fmt::format(
        "{}: rotation metadata ({:g} deg) ignored: frames are used as stored "
        "({}x{}), the orientation the camera calibration must be of",
        path_, rotation_deg_, width_, height_));
  }
  if (broke_off_) {
    out.push_back(fmt::format("{}: decoding stopped after {} of {} frames",
                              path_, frames_in_recording(),
                              count_hint_.value_or(0)));
  }
  return out;
}

// Up to the last frame read, lost ones included; a bag's frames are
// numbered as read.
long VideoSource::frames_in_recording() const {
  return bag_times_.empty() ? numbering_.last() + 1 : frames_read_;
}

void VideoSource::finish() {
  ended_ = true;
  if (capture_ && capture_->bag) bag_clock_ = capture_->bag->clock();
  if (capture_ && capture_->luma) {
    damaged_frames_ = capture_->luma->damaged();
    damage_to_end_ = capture_->luma->damage_to_end();
  }
  capture_.reset();
  const long frames = frames_in_recording();
  if (!image_dir_ && count_hint_ && frames < *count_hint_) broke_off_ = true;
  if (!times_.empty() && static_cast<long>(times_.size()) > frames &&
      !broke_off_) {
    throw_in_file(timestamps_path_,
                  fmt::format("has {} rows but {} has {} frames; expected one "
                              "row per frame",
                              times_.size(), path_, frames));
  }
}

bool VideoSource::read_video(cv::Mat& raw, std::shared_ptr<const void>& owner,
                             Frame& frame) {
  bool ok = false;
  if (capture_->luma) {
    cv::Mat1b luma;
    ok = capture_->luma->next(&luma, options_.decode, &owner);
    numbering_.skip(capture_->luma->damaged_untimed());
    raw = luma;
    frame.inter_coded = ok && capture_->luma->inter_coded();
  } else {
    QuietOpenCv quiet;
    try {
      ok = options_.decode ? capture_->cap.read(raw) && !raw.empty()
                           : capture_->cap.grab();
    } catch (const cv::Exception&) {
      ok = false;
    }
  }
  if (ok && options_.decode && (raw.cols != width_ || raw.rows != height_)) {
    ok = false;  // a corrupt frame; treat as the end of what decodes
  }
  if (ok) index_ = numbering_.next(capture_time_s());
  return ok;
}

bool VideoSource::read(Frame& frame) {
  if (ended_) return false;
  cv::Mat raw;
  std::shared_ptr<const void> owner;
  bool ok = true;
  frame.inter_coded = false;
  if (have_first_) {
    raw = first_;
    first_.release();
    have_first_ = false;
    if (!options_.decode) raw.release();
  } else if (image_dir_) {
    ok = next_image(raw);
  } else if (capture_->bag) {
    double t = 0;
    ok = capture_->bag->next(&raw, &t, options_.decode);
    if (ok) bag_times_.push_back(t);
    if (ok && options_.decode && (raw.cols != width_ || raw.rows != height_)) {
      throw_in_file(path_, fmt::format("frame {} is {}x{}, the first frame "
                                       "{}x{}; expected one frame size",
                                       frames_read_, raw.cols, raw.rows, width_,
                                       height_));
    }
  } else {
    ok = read_video(raw, owner, frame);
  }
  if (!ok) {
    finish();
    return false;
  }
  const long index = capture_ && capture_->bag ? frames_read_ : index_;
  if (!times_.empty() && index >= static_cast<long>(times_.size())) {
    throw_in_file(timestamps_path_,
                  fmt::format("has {} rows but {} has more frames (frame {} "
                              "has no time); expected one row per frame",
                              times_.size(), path_, index));
  }
  frame.index = index;
  frame.t = time_of(index);
  frame.pixels_owner.reset();
  if (raw.empty()) {
    frame.image.release();
  } else if (options_.gray && raw.channels() == 3) {
    cv::cvtColor(raw, frame.image, cv::COLOR_BGR2GRAY);
  } else if (options_.gray && raw.channels() == 4) {
    cv::cvtColor(raw, frame.image, cv::COLOR_BGRA2GRAY);
  } else if (!options_.gray && raw.channels() == 1) {
    cv::cvtColor(raw, frame.image, cv::COLOR_GRAY2BGR);
  } else {
    frame.image = raw;
    frame.pixels_owner = std::move(owner);
  }
  ++frames_read_;
  return true;
}

}  // namespace pushlab
