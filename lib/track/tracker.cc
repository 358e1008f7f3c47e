#include "pushlab/track/tracker.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <set>

#include "pushlab/io/input_error.h"
#include "pushlab/io/jobs.h"
#include "pushlab/io/read_ahead.h"
#include "pushlab/io/thread_cpu.h"
#include "pushlab/io/video_source.h"
#include "pushlab/track/bundle_detection.h"
#include "pushlab/track/bundle_frame.h"
#include "pushlab/track/coding_error.h"
#include "pushlab/track/excursions.h"
#include "pushlab/track/ordered_pipeline.h"
#include "pushlab/track/photometric_refinement.h"
#include "pushlab/track/pixel_budget.h"
#include "pushlab/track/rolling_shutter.h"
#include "pushlab/track/so3.h"
#include "pushlab/track/tag_candidates.h"
#include "pushlab/track/tag_detector.h"
#include "pushlab/track/tag_pose.h"
#include "pushlab/track/tracker_token.h"

namespace pushlab {
namespace {

// Serial detection state: window prediction and jump rejection.
class DetectionStage {
 public:
  DetectionStage(const Session& session, const TrackOptions& options)
      : detector_(session.manifest.tag.family),
        id_(session.manifest.tag.id),
        camera_(session.camera),
        size_m_(session.manifest.tag.size_m),
        options_(options),
        reach_(options.smoothing, session.manifest.video.fps) {}

  void operator()(Token& token) {
    const cv::Mat1b image = grey_image(token.frame);
    const long index = token.frame.index;
    const bool recent = have_last_ && index - last_frame_ == 1;
    std::optional<TagDetection> found;
    if (options_.use_roi && recent) {
      // The hand moves the tag a few pixels per frame, smoothly: the window
      // follows the last motion, and a lost window falls back to the full
      // frame. Its margin holds the white quiet zone (side / 8) and the
      // prediction error; a margin of 0.25 sides took 40 % longer than 0.15.
      // A big tag is found as well at a coarser decimation (its corners are
      // refined at full resolution); coarser than side / 60 found
      // half-occluded tags with corners 5-15 px off.
      const double side = side_px(last_corners_);
      const cv::Point2d motion =
          have_motion_ ? centroid(last_corners_) - centroid(previous_corners_)
                       : cv::Point2d(0, 0);
      const double margin =
          std::max(24.0, 0.15 * side) + 0.5 * cv::norm(motion);
      const double decimate = std::clamp(std::floor(side / 60), 2.0, 4.0);
      double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
      for (const cv::Point2d& corner : last_corners_) {
        const cv::Point2d p = corner + motion;
        x0 = std::min(x0, p.x), y0 = std::min(y0, p.y);
        x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
      }
      const cv::Rect roi(cv::Point(static_cast<int>(x0 - margin),
                                   static_cast<int>(y0 - margin)),
                         cv::Point(static_cast<int>(x1 + margin) + 1,
                                   static_cast<int>(y1 + margin) + 1));
      found = select(detector_.detect(image, roi, decimate), index);
    }
    if (!found) {
      // A tag lost under a finger comes back at about the size it had: within
      // a second it is searched for at its window's decimation (the whole
      // frame at 3 takes about 45 % of the time at 2, as windows did).
      double decimate = 0;  // the detector's own
      if (options_.use_roi && have_last_ &&
          token.frame.t - last_detection_t_ < 1.0) {
        decimate =
            std::clamp(std::floor(side_px(last_corners_) / 60), 2.0, 4.0);
      }
      found = select(detector_.detect(image, {}, decimate), index);
    }
    if (found) {
      const double dt = token.frame.t - last_detection_t_;
      const bool had_last = have_last_;
      token.detected = true;
      token.detection = *found;
      last_detection_t_ = token.frame.t;
      have_motion_ = recent;
      previous_corners_ = last_corners_;
      have_last_ = true;
      last_frame_ = index;
      last_corners_ = found->corners;
      if (recent && dt > 0 && camera_.line_delay_s != 0) {
        // The centre's image velocity since the previous frame (pixels to
        // normalised units by the focal lengths) times the line delay.
        const cv::Point2d v =
            (centroid(last_corners_) - centroid(previous_corners_)) / dt;
        token.shear = Eigen::Vector2d(v.x / camera_.fx(), v.y / camera_.fy()) *
                      camera_.line_delay_s;
      }
      solve_planar(token);
      if (token.detected) {
        // Followed as the smoothing follows: within its max_gap_s.
        const bool followed = had_last && dt <= options_.smoothing.max_gap_s;
        token.full_budget = reach_.needs_full_budget(
            followed, previous_corners_, last_corners_, dt,
            token.poses.front().translation.z(), camera_.fx());
      }
    }
  }

  std::vector<int> other_ids() const {
    return std::vector<int>(other_ids_.begin(), other_ids_.end());
  }
  long rejected() const { return rejected_; }
  const TagFamily& family() const { return detector_.family(); }

 private:
  std::optional<TagDetection> select(const std::vector<TagDetection>& all,
                                     long index) {
    std::optional<TagDetection> best;
    for (const TagDetection& d : all) {
      if (d.id != id_) {
        other_ids_.insert(d.id);
        continue;
      }
      bool plausible = d.margin >= options_.min_margin;
      if (plausible && have_last_ &&
          index - last_frame_ <= options_.jump_memory_frames) {
        const double jump =
            cv::norm(centroid(d.corners) - centroid(last_corners_));
        const double limit = options_.max_jump_tag_sizes *
                             side_px(last_corners_) *
                             static_cast<double>(index - last_frame_);
        plausible = jump <= limit;
      }
      if (!plausible) {
        ++rejected_;
        continue;
      }
      if (!best || d.margin > best->margin) best = d;
    }
    return best;
  }

  // Both planar solutions (unless the corners rule one out). With a recent
  // track, the one nearer the last frame's comes first and alone is
  // refined (refining both doubled the run time), unless the two are
  // within near_frontal_deg: then continuity cannot tell them apart (a tag
  // facing the camera within ~2 deg has solutions ~4 deg apart, and the
  // track followed the mirror one for 60 frames), and both are refined for
  // choose() to weigh.
  void solve_planar(Token& token) {
    std::vector<TagPose> poses =
        tag_pose_candidates(camera_, token.detection.corners, size_m_);
    if (poses.empty()) {
      token.detected = false;
      return;
    }
    if (poses.size() > 1 &&
        poses[1].reproj_px > std::max(4 * poses[0].reproj_px, 1.0)) {
      poses.resize(1);
    }
    const double t = token.frame.t;
    const bool recent = have_pose_ && t - last_pose_t_ < 0.5;
    if (poses.size() > 1 && recent) {
      if (rotation_angle(poses[1].rotation, last_pose_) <
          rotation_angle(poses[0].rotation, last_pose_)) {
        std::swap(poses[0], poses[1]);
      }
      token.refine_all = rotation_angle(poses[0].rotation, poses[1].rotation) <
                         options_.near_frontal_deg * M_PI / 180;
    }
    last_pose_ = poses[0].rotation;
    last_pose_t_ = t;
    have_pose_ = true;
    token.poses = std::move(poses);
  }

  TagDetector detector_;
  int id_;
  CameraModel camera_;
  double size_m_;
  TrackOptions options_;
  SmoothingReach reach_;
  bool have_pose_ = false;
  Eigen::Matrix3d last_pose_;
  double last_pose_t_ = 0;
  bool have_last_ = false;
  long last_frame_ = 0;
  double last_detection_t_ = 0;
  std::array<cv::Point2d, 4> last_corners_;
  bool have_motion_ = false;  // previous_corners_ from the frame before
  std::array<cv::Point2d, 4> previous_corners_;
  std::set<int> other_ids_;
  long rejected_ = 0;
};

// The frame's sd from the candidate's covariance: the object position
// t + R offset moves with the rotation too.
void set_sd(TrackedFrame& out, const Eigen::Matrix3d& rotation,
            const Eigen::Matrix<double, 6, 6>& cov,
            const Eigen::Vector3d& offset) {
  out.rotation_sd_rad =
      cov.topLeftCorner<3, 3>().diagonal().cwiseMax(0).cwiseSqrt();
  // d(t + R Exp(w) offset) = dt - R [offset]x w.
  Eigen::Matrix<double, 3, 6> j;
  j.leftCols<3>() = -rotation * skew(offset);
  j.rightCols<3>() = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d position = j * cov * j.transpose();
  out.position_sd_m = position.diagonal().cwiseMax(0).cwiseSqrt();
}

void set_sd(TrackedFrame& out, const Candidate& candidate,
            const Eigen::Vector3d& offset) {
  set_sd(out, candidate.pose.rotation, candidate.covariance, offset);
}

// The covariance a tracked frame's sd comes from: a refined candidate's
// model covariance, which the session's inflation scales once every frame
// is read (apply_session_inflation), its own otherwise.
const Eigen::Matrix<double, 6, 6>& kept_covariance(const Candidate& c) {
  return c.refined ? c.model_covariance : c.covariance;
}

// The other planar solution of a frame, for the smoothing's second pass: the
// pose and the sd set_sd makes of kept_covariance. Only these ~170 bytes
// are kept per frame (a Candidate holds ~1 kB): on a long video (10^5
// frames and more) the difference is hundreds of MB.
struct AlternatePose {
  size_t index = 0;  // into Track::frames
  Eigen::Matrix3d rotation;
  Eigen::Vector3d position_m;  // of the object
  double reproj_px = 0;
  Eigen::Vector3d rotation_sd_rad, position_sd_m;
  bool refined = false;
};

TrackedFrame to_frame(const Frame& frame, const Token& token,
                      const Candidate& candidate,
                      const Eigen::Vector3d& offset) {
  TrackedFrame out;
  out.frame = frame.index;
  out.t = frame.t;
  out.detected = true;
  out.rotation = candidate.pose.rotation;
  out.position_m =
      candidate.pose.translation + candidate.pose.rotation * offset;
  out.reproj_px = candidate.pose.reproj_px;
  out.margin = token.detection.margin;
  set_sd(out, candidate, offset);
  return out;
}

}  // namespace

int refinement_pixels(const TrackOptions& options, double fps) {
  const SmoothingOptions& s = options.smoothing;
  if (!options.smooth || !(fps > 0)) return options.max_pixels;
  const double window_frames =
      std::max(s.min_half_window_frames, s.half_window_s * fps);
  const double budget =
      options.max_pixels * s.min_half_window_frames / window_frames;
  return std::clamp(static_cast<int>(std::lround(budget)),
                    std::min(options.min_pixels, options.max_pixels),
                    options.max_pixels);
}

namespace {

// One run of track_video: the video, the detection and refinement stages,
// and the track they build frame by frame.
class VideoTracker {
 public:
  VideoTracker(const Session& session, const TrackOptions& options,
               const ProgressCallback& progress);
  VideoTracker(const VideoTracker&) = delete;
  VideoTracker& operator=(const VideoTracker&) = delete;

  Track run();

 private:
  static int job_count(const TrackOptions& options);
  static VideoSourceOptions video_options(int jobs);
  void check_frame_size() const;
  void make_stages();
  void run_pipeline();
  // The pipeline's stages after detection (DetectionStage).
  std::unique_ptr<Token> read_token();
  void detect_token(Token& token) {
    if (bundle_detection_) {
      (*bundle_detection_)(token);
    } else {
      (*detection_)(token);
    }
  }
  void refine_token(Token& token);
  // The full budget for a frame the smoothing will not average; the
  // refiners' own (refinement_pixels) otherwise.
  std::optional<int> frame_budget(bool full) const {
    return full ? std::optional<int>(options_.max_pixels) : std::nullopt;
  }
  void collect(std::unique_ptr<Token> token);
  // The fused frame; with rolling_shutter(), shear gets its correction.
  TrackedFrame collect_bundle(const Token& token,
                              std::optional<ShearCorrection>* shear);
  void finish_counts();
  void check_detected() const;
  void apply_session_inflation();
  void correct_shear();
  // A rolling shutter of known line delay: refined poses (a bundle's from
  // its tags') are moved to the principal row's time.
  bool rolling_shutter() const { return session_.camera.line_delay_s != 0; }
  void smooth(std::vector<TrackedFrame>& measured);

  const Session& session_;
  const SessionManifest& manifest_;
  const TrackOptions& options_;
  const ProgressCallback& progress_;
  const Eigen::Vector3d offset_;
  const int jobs_;
  VideoSource source_;
  const std::string video_;
  std::optional<ReadAhead> reader_;
  std::unique_ptr<DetectionStage> detection_;
  std::unique_ptr<PhotometricRefiner> refiner_;
  // tag.bundle sessions instead: the layout, its detection and one refiner
  // per bundle tag (the template differs per id).
  std::vector<BundleTagLayout> layout_;
  std::unique_ptr<BundleDetectionStage> bundle_detection_;
  std::vector<std::unique_ptr<PhotometricRefiner>> bundle_refiners_;
  Track track_;
  // The alternative planar solutions, in frame order, of the frames that
  // have one.
  std::vector<AlternatePose> alternates_;
  // With rolling_shutter() only, per alternate: its refinement's shear
  // correction (kept apart: ~180 bytes a frame that global-shutter
  // sessions do not need).
  std::vector<std::optional<ShearCorrection>> alternate_shear_;
  // Per frame, the sandwich inflation of its kept solution when refined
  // (its sd then the model's), NaN otherwise: for the session's inflation.
  std::vector<double> kept_inflation_;
  // Per frame with rolling_shutter(): the kept refinement's sensitivity
  // to the shear (none for a corner pose or an undetected frame).
  std::vector<std::optional<ShearCorrection>> shear_corrections_;
  bool at_end_ = false;
  std::optional<Eigen::Matrix3d> previous_;
  double previous_t_ = 0;
  std::atomic<double> refinement_cpu_{0};  // refine_token runs in parallel
  std::atomic<long> refinements_run_{0}, refinements_left_start_{0},
      refinements_stopped_{0};
};

VideoTracker::VideoTracker(const Session& session, const TrackOptions& options,
                           const ProgressCallback& progress)
    : session_(session),
      manifest_(session.manifest),
      options_(options),
      progress_(progress),
      offset_(manifest_.tag.object_offset_m[0],
              manifest_.tag.object_offset_m[1],
              manifest_.tag.object_offset_m[2]),
      jobs_(job_count(options)),
      source_(session.dir, manifest_, video_options(jobs_)),
      video_(source_.path()) {
  check_frame_size();
  // About a second of video read ahead absorbs the frames where the tag is
  // lost and the whole frame is searched (~20x a window's time). Decoding
  // starts before the per-pixel rays of the refiner are computed.
  constexpr size_t kReadAhead = 32;
  if (jobs_ > 1) reader_.emplace(source_, kReadAhead);
  make_stages();
  track_.frames_expected = source_.frame_count_hint().value_or(0);
}

int VideoTracker::job_count(const TrackOptions& options) {
  return resolve_jobs(options.jobs);
}

VideoSourceOptions VideoTracker::video_options(int jobs) {
  VideoSourceOptions video_options;
  // With two or more jobs, decoding (the one serial stage) has a thread of
  // its own (ReadAhead) and the arena's threads detect and refine. libav's
  // frame threading costs ~20 % more CPU for its synchronisation, so it is
  // left for machines with cores to spare.
  video_options.decoder_threads = 1 + jobs / 4;
  return video_options;
}

void VideoTracker::check_frame_size() const {
  if (source_.width() != session_.camera.width ||
      source_.height() != session_.camera.height) {
    throw InputError(
        fmt::format("{}: frames are {}x{} but {} is calibrated for {}x{}",
                    video_, source_.width(), source_.height(), manifest_.camera,
                    session_.camera.width, session_.camera.height));
  }
}

void VideoTracker::make_stages() {
  try {
    PhotometricOptions photometric;
    photometric.max_pixels = refinement_pixels(options_, manifest_.video.fps);
    photometric.stop_outside_start = options_.stop_refinement_outside_start;
    if (!manifest_.tag.bundle.empty()) {
      layout_ = bundle_layout(manifest_.tag);
      bundle_detection_ =
          std::make_unique<BundleDetectionStage>(session_, options_, layout_);
      for (const BundleTagLayout& tag : layout_) {
        bundle_refiners_.push_back(
            options_.refine
                ? std::make_unique<PhotometricRefiner>(
                      session_.camera,
                      make_tag_template(bundle_detection_->family(), tag.id),
                      tag.size_m, photometric)
                : nullptr);
      }
      return;
    }
    detection_ = std::make_unique<DetectionStage>(session_, options_);
    if (options_.refine) {
      refiner_ = std::make_unique<PhotometricRefiner>(
          session_.camera,
          make_tag_template(detection_->family(), manifest_.tag.id),
          manifest_.tag.size_m, photometric);
    }
  } catch (const std::invalid_argument& e) {
    throw InputError(
        fmt::format("{}/session.yaml: key 'tag': {}", session_.dir, e.what()));
  }
}

// The calling thread and jobs - 1 others detect and refine; with the
// decoding thread that is one thread more than cores, and one of them runs
// in the background (nice 19, run_ordered_pipeline): decoding, the serial
// stage, keeps its core, and that thread takes what decoding leaves idle
// when it is ahead.
void VideoTracker::run_pipeline() {
  const size_t tokens = static_cast<size_t>(2 * jobs_ + 2);
  try {
    run_ordered_pipeline<Token>(
        jobs_, tokens, /*background=*/jobs_ > 1,
        [this]() -> std::unique_ptr<Token> {
          std::unique_ptr<Token> token = read_token();
          if (token) {
            const double cpu = thread_cpu_seconds();
            detect_token(*token);
            track_.cpu_detection_s += thread_cpu_seconds() - cpu;
          }
          return token;
        },
        [this](Token& token) { refine_token(token); },
        [this](std::unique_ptr<Token> token) { collect(std::move(token)); });
  } catch (const cv::Exception& e) {
    throw InputError(fmt::format("{}: {}", video_, e.what()));
  }
}

std::unique_ptr<Token> VideoTracker::read_token() {
  auto token = std::make_unique<Token>();
  const double cpu = thread_cpu_seconds();
  const bool more = !at_end_ && (reader_ ? reader_->next(token->frame)
                                         : source_.read(token->frame));
  if (!reader_) track_.cpu_decode_s += thread_cpu_seconds() - cpu;
  if (!more) {
    at_end_ = true;
    return nullptr;
  }
  return token;
}

// Parallel: called on several threads at once.
void VideoTracker::refine_token(Token& token) {
  const double cpu = thread_cpu_seconds();
  RefinementCounts counts;
  if (token.detected && bundle_detection_) {
    for (TagView& view : token.views) {
      view.candidates =
          solve_candidates(session_.camera, cv::Mat1b(token.frame.image),
                           view.poses, view.refine_all, view.detection.corners,
                           layout_[view.layout_index].size_m,
                           bundle_refiners_[view.layout_index].get(),
                           frame_budget(view.full_budget), &counts);
    }
  } else if (token.detected) {
    token.candidates = solve_candidates(
        session_.camera, cv::Mat1b(token.frame.image), token.poses,
        token.refine_all, token.detection.corners, manifest_.tag.size_m,
        refiner_.get(), frame_budget(token.full_budget), &counts, token.shear);
  }
  refinement_cpu_ += thread_cpu_seconds() - cpu;
  refinements_run_ += counts.run;
  refinements_left_start_ += counts.left_start;
  refinements_stopped_ += counts.stopped;
  // Only poses travel further: the frame's buffer goes back to the decoder.
  token.frame.image.release();
  token.frame.pixels_owner.reset();
}

void VideoTracker::collect(std::unique_ptr<Token> token) {
  TrackedFrame f;
  f.frame = token->frame.index;
  f.t = token->frame.t;
  double inflation = NAN;
  std::optional<ShearCorrection> shear;
  if (bundle_detection_) {
    f = collect_bundle(*token, &shear);
  } else if (token->detected && !token->candidates.empty()) {
    const bool recent = previous_ && f.t - previous_t_ < 0.5;
    const size_t k =
        choose_candidate(token->candidates, recent ? &*previous_ : nullptr);
    const Candidate& chosen = token->candidates[k];
    f = to_frame(token->frame, *token, chosen, offset_);
    if (chosen.refined) {
      set_sd(f, chosen.pose.rotation, chosen.model_covariance, offset_);
      inflation = chosen.inflation;
      if (rolling_shutter()) shear = chosen.shear;
    }
    if (token->candidates.size() > 1) {
      const Candidate& other = token->candidates[1 - k];
      TrackedFrame sd;
      set_sd(sd, other.pose.rotation, kept_covariance(other), offset_);
      alternates_.push_back(
          {track_.frames.size(), other.pose.rotation,
           other.pose.translation + other.pose.rotation * offset_,
           other.pose.reproj_px, sd.rotation_sd_rad, sd.position_sd_m,
           other.refined});
      if (rolling_shutter()) {
        alternate_shear_.push_back(other.refined ? std::optional(other.shear)
                                                 : std::nullopt);
      }
    }
    previous_ = f.rotation;
    previous_t_ = f.t;
  }
  f.inter_coded = token->frame.inter_coded;
  track_.frames.push_back(f);
  kept_inflation_.push_back(inflation);
  if (rolling_shutter()) shear_corrections_.push_back(shear);
  if (progress_) {
    progress_(static_cast<long>(track_.frames.size()), track_.frames_expected);
  }
}

// The bundle pose fused from the frame's tags (bundle_frame.h); the frame
// is undetected when no bundle tag is seen.
TrackedFrame VideoTracker::collect_bundle(
    const Token& token, std::optional<ShearCorrection>* shear) {
  TrackedFrame f;
  f.frame = token.frame.index;
  f.t = token.frame.t;
  if (!token.detected) return f;
  const bool recent = previous_ && f.t - previous_t_ < 0.5;
  const BundleFrame fused =
      fuse_views(token.views, layout_, session_.camera,
                 recent ? &*previous_ : nullptr, options_.bundle_chi2_gate);
  if (!fused.ok) return f;
  track_.bundle_tags_dropped += fused.dropped;
  f.detected = true;
  f.rotation = fused.fused.pose.rotation;
  f.position_m =
      fused.fused.pose.translation + fused.fused.pose.rotation * offset_;
  f.reproj_px = fused.reproj_px;
  f.margin = fused.margin;
  set_sd(f, fused.fused, offset_);
  if (rolling_shutter() && fused.refined) *shear = fused.fused.shear;
  previous_ = f.rotation;
  previous_t_ = f.t;
  return f;
}

void VideoTracker::finish_counts() {
  if (reader_) track_.cpu_decode_s = reader_->decode_cpu_s();
  track_.cpu_refinement_s = refinement_cpu_.load();
  track_.refinements = refinements_run_.load();
  track_.refinements_left_start = refinements_left_start_.load();
  track_.refinements_stopped = refinements_stopped_.load();
  track_.frames_read = source_.frames_read();
  track_.broke_off = source_.broke_off();
  track_.other_ids_seen = bundle_detection_ ? bundle_detection_->other_ids()
                                            : detection_->other_ids();
  track_.rejected = bundle_detection_ ? bundle_detection_->rejected()
                                      : detection_->rejected();
  track_.frames_lost = source_.frames_lost();
  for (std::string& w : source_.warnings()) {
    track_.warnings.push_back(std::move(w));
  }
}

void VideoTracker::check_detected() const {
  const long detected =
      std::count_if(track_.frames.begin(), track_.frames.end(),
                    [](const TrackedFrame& frame) { return frame.detected; });
  if (detected != 0) return;
  std::string seen;
  for (int id : track_.other_ids_seen) {
    seen += (seen.empty() ? "" : ", ") + std::to_string(id);
  }
  if (!layout_.empty()) {
    std::vector<int> ids;
    for (const BundleTagLayout& tag : layout_) ids.push_back(tag.id);
    throw InputError(fmt::format(
        "{}: no tag {} of ids {} (tag.bundle in session.yaml) found in any "
        "of {} frames; ids seen: {}",
        video_, manifest_.tag.family, fmt::join(ids, ", "), track_.frames_read,
        seen.empty() ? "none" : seen));
  }
  throw InputError(fmt::format(
      "{}: tag {} id {} (tag.id in session.yaml) not found in any of {} "
      "frames; ids seen: {}",
      video_, manifest_.tag.family, manifest_.tag.id, track_.frames_read,
      seen.empty() ? "none" : seen));
}

// Smooths, takes the planar solution consistent with the smoothed track,
// then smooths again: a single flipped frame cannot survive its neighbours.
// The swapped frames go into `measured` for the second pass and back out
// after it (the coding error is measured on the first solutions): one copy
// of the track fewer than a swapped copy of `measured`.
void VideoTracker::smooth(std::vector<TrackedFrame>& measured) {
  smooth_track(track_.frames, measured, options_.smoothing);
  std::vector<std::pair<size_t, TrackedFrame>> originals;
  for (const AlternatePose& alt : alternates_) {
    TrackedFrame& f = measured[alt.index];
    if (!f.detected) continue;
    const Eigen::Matrix3d& smoothed = track_.frames[alt.index].rotation;
    if (rotation_angle(alt.rotation, smoothed) <
        rotation_angle(f.rotation, smoothed)) {
      originals.emplace_back(alt.index, f);
      f.rotation = alt.rotation;
      f.position_m = alt.position_m;
      f.reproj_px = alt.reproj_px;
      f.rotation_sd_rad = alt.rotation_sd_rad;
      f.position_sd_m = alt.position_sd_m;
    }
  }
  alternates_ = {};  // done with
  if (originals.empty()) return;
  track_.frames = measured;
  smooth_track(track_.frames, measured, options_.smoothing);
  for (auto& [i, f] : originals) measured[i] = std::move(f);
}

// One frame's sandwich inflation rests on ~20 edge lines and scatters by
// ~30 %; as weights of the smoothing such noise cost precision (V_r p95 up
// 5-15 % on generated sessions). How much the edges' errors are shared is a
// property of the camera and the scene: the session's median inflation
// scales every refined frame's model covariance, whose shape and relative
// size come from the frame's own residuals and geometry. (Bundle frames keep
// their fused covariance: the reduced chi-square of their tags scales it.)
// The sd is linear in the covariance's scale: the refined frames' sd, the
// model's, times the square root of the session's inflation.
void VideoTracker::apply_session_inflation() {
  std::vector<double> inflation;
  for (double c : kept_inflation_) {
    if (std::isfinite(c)) inflation.push_back(c);
  }
  if (inflation.empty()) return;
  std::nth_element(inflation.begin(), inflation.begin() + inflation.size() / 2,
                   inflation.end());
  const double session = inflation[inflation.size() / 2];
  const double scale = std::sqrt(session);
  for (size_t i = 0; i < track_.frames.size(); ++i) {
    if (!std::isfinite(kept_inflation_[i])) continue;
    track_.frames[i].rotation_sd_rad *= scale;
    track_.frames[i].position_sd_m *= scale;
  }
  for (AlternatePose& alt : alternates_) {
    if (!alt.refined) continue;
    alt.rotation_sd_rad *= scale;
    alt.position_sd_m *= scale;
  }
  kept_inflation_ = {};  // done with
  track_.refinement_inflation = session;
}

// Every refined pose, and its alternate, moved to the time the principal
// row is read, by the tag's image velocity from the measured track (taken
// before any pose moves).
void VideoTracker::correct_shear() {
  if (!rolling_shutter()) return;
  const double delay = session_.camera.line_delay_s;
  const double gap = options_.smoothing.max_gap_s;
  for (size_t k = 0; k < alternate_shear_.size(); ++k) {
    if (!alternate_shear_[k]) continue;
    AlternatePose& alt = alternates_[k];
    const ShearCorrection& c = *alternate_shear_[k];
    move_to_principal_row(
        alt.rotation, alt.position_m,
        c.change(frame_shear(track_.frames, alt.index, c, offset_, delay, gap)),
        offset_);
  }
  alternate_shear_ = {};

  track_.rolling_shutter_frames = correct_rolling_shutter(
      track_.frames, shear_corrections_, offset_, delay, gap);
  shear_corrections_ = {};
}

Track VideoTracker::run() {
  run_pipeline();
  finish_counts();
  check_detected();
  apply_session_inflation();
  // Before smoothing, which would keep an excursion as a segment of its own;
  // before the rolling-shutter correction, whose velocities would take an
  // excursion for a neighbour, and which must not decide what is one (a
  // line delay a fifth off turned a fast frame of visp-rbt-a into one).
  track_.rejected += reject_excursions(track_.frames, options_.smoothing);
  correct_shear();
  // The intra frames' jumps on the measured frames (the smoothing would
  // hide them), whether the object moved on the smoothed ones.
  std::vector<TrackedFrame> measured = track_.frames;
  if (options_.smooth) smooth(measured);
  const CodingError coding = estimate_coding_error(measured, track_.frames);
  add_coding_error(track_.frames, coding);
  track_.coding_sd = coding.sd;
  track_.coding_intra_frames = coding.intra_frames;
  if (!coding.sd.allFinite()) {
    track_.warnings.push_back(fmt::format(
        "{}: {} tracked frames are inter-coded (predicted from other frames) "
        "but only {} intra frames have the tracked neighbours to measure the "
        "error this coding adds; the sd of poses and pushes leaves it out (a "
        "video with an intra frame every second or two, e.g. ffmpeg -g 30, "
        "has it measured)",
        video_, coding.inter_frames, coding.intra_frames));
  }
  return std::move(track_);
}

}  // namespace

Track track_video(const Session& session, const TrackOptions& options,
                  const ProgressCallback& progress) {
  return VideoTracker(session, options, progress).run();
}

}  // namespace pushlab
