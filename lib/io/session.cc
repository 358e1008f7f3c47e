#include "pushlab/io/session.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>

#include "pushlab/io/bag_reader.h"
#include "pushlab/io/bag_streams.h"
#include "pushlab/io/biotac_rows.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/time_text.h"
#include "pushlab/io/video_source.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

// A file the manifest names must exist; the message says which key named it.
std::string session_file(const std::string& dir, const std::string& relative,
                         const std::string& key) {
  const std::string path = (fs::path(dir) / relative).string();
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    throw_in_file(path, fmt::format("not found (named by session.yaml key "
                                    "'{}')",
                                    key));
  }
  return path;
}

// The spring finger's PDC is what spring_pdc is made of: a log without it
// cannot give what session.yaml promises.
void check_spring_finger(const std::string& dir, const SessionManifest& m,
                         const BiotacLog& log) {
  if (!m.spring_finger || log.pdc.count(*m.spring_finger)) return;
  const std::string& finger = *m.spring_finger;
  std::string column = finger + "_pdc";
  if (log.mapped) column += " (mapped by no biotac.columns key)";
  if (log.ros_form) {
    const auto& order = m.biotac.fingers;
    const auto it = std::find(order.begin(), order.end(), finger);
    column = it == order.end()
                 ? column + " (not in biotac.fingers)"
                 : fmt::format("field.tactiles{}.pdc", it - order.begin());
  }
  std::string have;
  for (const auto& entry : log.pdc) {
    have += (have.empty() ? "" : ", ") + entry.first;
  }
  throw_in_file(
      log.file,
      fmt::format("missing column '{}' for spring_finger {} (named "
                  "by {} key 'spring_finger'; PDC columns present: "
                  "{})",
                  column, finger, (fs::path(dir) / "session.yaml").string(),
                  have.empty() ? "none" : have));
}

BiotacReadOptions biotac_read_options(const std::string& dir,
                                      const SessionManifest& m) {
  BiotacReadOptions options;
  options.columns = m.biotac.columns;
  options.time_unit = m.biotac.time_unit;
  options.manifest = (fs::path(dir) / "session.yaml").string();
  options.clock_offset_s = m.biotac.clock_offset_s;
  return options;
}

}  // namespace

void stream_biotac(const Session& s, const std::vector<BiotacRowSink*>& sinks) {
  const SessionManifest& m = s.manifest;
  if (m.biotac.topic || s.biotac.timeline.rows() == 0) {
    replay_rows(s.biotac, m.biotac.clock_offset_s, sinks);
    return;
  }
  BiotacReadOptions options = biotac_read_options(s.dir, m);
  options.keep.emplace();  // no rows kept
  options.sinks = sinks;
  read_biotac_log(s.biotac.file, m.biotac.fingers, m.push_finger, options);
}

double timing_lead(const SessionManifest::Timing& timing) {
  return std::min(
      {timing.baseline_s[0], timing.window_s[0], timing.samples_s[0]});
}

double timing_tail(const SessionManifest::Timing& timing) {
  return std::max(
      {timing.baseline_s[1], timing.window_s[1], timing.samples_s[3]});
}

std::vector<std::pair<double, double>> push_spans(
    const PushLog& pushes, const SessionManifest::Timing& timing,
    const std::pair<double, double>& margins_s) {
  std::vector<std::pair<double, double>> spans;
  for (const PushCommand& push : pushes.pushes) {
    spans.push_back({push.t_start + timing_lead(timing) - margins_s.first,
                     push.t_start + timing_tail(timing) + margins_s.second});
  }
  return spans;
}

Session open_session(const std::string& dir,
                     const SessionOpenOptions& options) {
  Session s;
  s.dir = dir;
  s.manifest = read_session_manifest(dir);
  const SessionManifest& m = s.manifest;

  std::unique_ptr<BagReader> bag;
  if (m.bag) {
    bag =
        std::make_unique<BagReader>(session_file(dir, m.bag->file, "bag.file"));
    for (const auto& w : bag->summary().warnings) s.warnings.push_back(w);
  }
  const std::string camera_path =
      m.camera_topic ? bag_stream_name(bag->summary().path, *m.camera_topic)
                     : session_file(dir, m.camera, "camera");
  s.camera = m.camera_topic ? read_bag_camera(*bag, *m.camera_topic)
                            : read_camera_model(camera_path);
  StreamClock clock;
  if (m.pushes_topic) {
    s.pushes = read_bag_pushes(*bag, *m.pushes_topic, m.bag->time, &clock);
    s.clocks.push_back(clock);
  } else {
    s.pushes = read_push_log(session_file(dir, m.pushes, "pushes"));
  }
  if (m.biotac.topic) {
    // A bag's log is read whole (its messages are not read line by line).
    s.biotac = read_bag_biotac(*bag, *m.biotac.topic, m.biotac.fingers,
                               m.push_finger, m.bag->time, &clock);
    s.clocks.push_back(clock);
  } else {
    BiotacReadOptions biotac_options = biotac_read_options(dir, m);
    if (options.biotac_margins_s) {
      biotac_options.keep =
          push_spans(s.pushes, m.timing, *options.biotac_margins_s);
    }
    s.biotac = read_biotac_log(session_file(dir, m.biotac.file, "biotac.file"),
                               m.biotac.fingers, m.push_finger, biotac_options);
  }
  check_spring_finger(dir, m, s.biotac);
  for (std::string& w : s.biotac.interval_changes()) {
    s.warnings.push_back(std::move(w));
  }

  // The constructor decodes the first frame, which gives the frame size.
  VideoSourceOptions video_options;
  video_options.decode = false;
  VideoSource video(dir, m, video_options);
  VideoSummary& v = s.video;
  v.path = video.path();
  v.image_dir = video.is_image_dir();
  v.timestamps = video.timestamps_path();
  v.width = video.width();
  v.height = video.height();
  v.frame_count_hint = video.frame_count_hint();
  if (s.camera.width != v.width || s.camera.height != v.height) {
    throw_at_key(
        camera_path, s.camera.width != v.width ? "image_width" : "image_height",
        fmt::format("calibrated image size {}x{} differs from the video frame "
                    "size {}x{} ({}); expected the calibration of this camera "
                    "mode",
                    s.camera.width, s.camera.height, v.width, v.height,
                    v.path));
  }

  if (options.scan_video) {
    Frame frame;
    long first = -1, last = -1;  // frame numbers, lost frames between them
    while (video.read(frame)) {
      if (first < 0) first = frame.index, v.t_first = frame.t;
      last = frame.index;
      v.t_last = frame.t;
    }
    v.frames = video.frames_read();
    v.frame_span = last - first + 1;
    v.frames_lost = video.frames_lost();
    v.broke_off = video.broke_off();
    for (std::string& w : video.warnings()) {
      s.warnings.push_back(std::move(w));
    }
    if (v.broke_off) {
      if (!v.timestamps.empty() && video.timestamp_rows() > v.frames) {
        s.warnings.push_back(fmt::format(
            "{}: {} rows for {} decoded frames; the rest are unused",
            v.timestamps, video.timestamp_rows(), v.frames));
      }
    }
  } else {
    v.frames = !v.timestamps.empty() ? video.timestamp_rows()
                                     : v.frame_count_hint.value_or(1);
    v.t_first = video.time_of(0);
    v.t_last = !v.timestamps.empty() ? video.time_of(v.frames - 1)
                                     : video.last_frame_time();
  }
  if (const auto c = video.bag_clock()) s.clocks.insert(s.clocks.begin(), *c);
  v.fps = v.frames > 1 && v.t_last > v.t_first
              ? static_cast<double>(std::max(v.frames, v.frame_span) - 1) /
                    (v.t_last - v.t_first)
              : m.video.fps;

  // The span where both streams exist, on the session clock.
  const double offset = m.biotac.clock_offset_s;
  const BiotacTimeline biotac_times = s.biotac.whole();
  const double b_first = biotac_times.first() + offset;
  const double b_last = biotac_times.last() + offset;
  s.t_begin = std::max(v.t_first, b_first);
  s.t_end = std::min(v.t_last, b_last);
  if (!(s.t_end > s.t_begin)) {
    const std::string manifest_file = (fs::path(dir) / "session.yaml").string();
    // The offset that starts the BioTac log with the video: a first guess a
    // user can refine with a sync event (docs/your-recordings.md).
    throw_at_key(
        manifest_file, "biotac.clock_offset_s",
        fmt::format("the BioTac log [{}, {}] s and the video [{}, {}] s do not "
                    "overlap on the session clock; expected a clock offset "
                    "that aligns them, e.g. biotac.clock_offset_s: {} (now {}) "
                    "starts the BioTac log with the video",
                    seconds_text(b_first), seconds_text(b_last),
                    seconds_text(v.t_first), seconds_text(v.t_last),
                    seconds_text(offset + (v.t_first - b_first)),
                    seconds_text(offset)));
  }

  const double lead = timing_lead(m.timing);
  const double tail = timing_tail(m.timing);
  for (const PushCommand& push : s.pushes.pushes) {
    PushCoverage c;
    c.push_id = push.push_id;
    c.line = push.line;
    c.t_from = push.t_start + lead;
    c.t_to = push.t_start + tail;
    // Relative to t_start: on an epoch clock (~1.6e9 s) the absolute ends
    // round, and a fully covered window would come out as 99.99... %.
    const double overlap = std::min(tail, s.t_end - push.t_start) -
                           std::max(lead, s.t_begin - push.t_start);
    c.fraction = overlap > 0 ? std::min(1.0, overlap / (tail - lead)) : 0.0;
    if (!(c.fraction > 0)) {
      const bool before = c.t_to <= s.t_begin;
      throw_at_line(
          s.pushes.file, push.line,
          fmt::format(
              "push {}: window [{}, {}] s lies outside the recording "
              "[{}, {}] s (video and BioTac on the session clock), {} "
              "s {} it; expected t_start within the recording",
              push.push_id, seconds_text(c.t_from), seconds_text(c.t_to),
              seconds_text(s.t_begin), seconds_text(s.t_end),
              seconds_text(before ? s.t_begin - c.t_to : c.t_from - s.t_end),
              before ? "before" : "after"));
    }
    s.coverage.push_back(c);
  }
  for (std::string& w : push_log_warnings(s.pushes, lead, tail)) {
    s.warnings.push_back(std::move(w));
  }
  return s;
}

}  // namespace pushlab
