// pushlab info SESSION: validates a session and prints what it holds.

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "bag_info.h"
#include "command.h"
#include "pushlab/io/session.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

std::string camera_form(const std::string& path) {
  std::ifstream in(path);
  std::string first;
  std::getline(in, first);
  return first.rfind("%YAML", 0) == 0 ? "OpenCV FileStorage"
                                      : "ROS camera_info";
}

// Rounded down: a window 99.96 % covered is not "100 %" covered.
double covered_percent(double fraction) {
  return std::floor(1000.0 * fraction) / 10.0;
}

std::string join_numbers(const std::set<double>& values) {
  std::string out;
  for (double v : values)
    out += (out.empty() ? "" : " ") + fmt::format("{:g}", v);
  return out;
}

// Per bag stream: the clock its times came from and how far the other
// clock was (receive time - header.stamp).
void print_clocks(const Session& session) {
  const SessionManifest& m = session.manifest;
  fmt::print("bag           {} (stream times: {})\n", m.bag->file,
             m.bag->time == "header" ? "header.stamp" : "receive time");
  for (const StreamClock& c : session.clocks) {
    fmt::print("  {:<7}     {}: {} messages, {}\n", c.stream, c.topic,
               c.messages,
               c.lag_median_ms
                   ? fmt::format("receive time - header.stamp median {:.3f} "
                                 "ms (min {:.3f}, max {:.3f} ms)",
                                 *c.lag_median_ms, *c.lag_min_ms, *c.lag_max_ms)
                   : std::string("no header: receive time only"));
  }
}

// Name, clocks, video, camera and tag.
void print_overview(const Session& session) {
  const SessionManifest& m = session.manifest;
  const VideoSummary& v = session.video;
  fmt::print("session       {}  ({})\n", m.name, session.dir);
  fmt::print(
      "experiment    {}, manipulation {}, support {}, push finger {}{}\n",
      m.experiment, m.manipulation, m.support_model, m.push_finger,
      m.spring_finger ? ", spring finger " + *m.spring_finger : "");
  if (m.group) fmt::print("group         {}\n", *m.group);
  const double t0 = std::min(
      v.t_first, session.biotac.whole().first() + m.biotac.clock_offset_s);
  const double t1 = std::max(
      v.t_last, session.biotac.whole().last() + m.biotac.clock_offset_s);
  fmt::print(
      "duration      {:.3f} s (session clock {:.3f} .. {:.3f} s; video "
      "and BioTac both {:.3f} .. {:.3f} s)\n",
      t1 - t0, t0, t1, session.t_begin, session.t_end);
  fmt::print(
      "video         {} ({}): {} frames{}{}, {}x{}, {:.3f} fps, {:.3f} "
      ".. {:.3f} s\n",
      m.video.topic ? v.path : m.video.file,
      m.video.topic ? "bag topic"
      : v.image_dir ? "image directory"
                    : "video file",
      v.frames,
      v.frames_lost > 0 ? fmt::format(" ({} lost)", v.frames_lost) : "",
      v.broke_off
          ? fmt::format(" of {} announced (broke off)", *v.frame_count_hint)
          : "",
      v.width, v.height, v.fps, v.t_first, v.t_last);
  if (m.bag) print_clocks(session);
  fmt::print(
      "timestamps    {}\n",
      m.video.topic
          ? fmt::format("from the bag ({})",
                        m.bag->time == "header" ? "each message's header.stamp"
                                                : "each message's receive time")
      : v.timestamps.empty() ? fmt::format("from fps: t_i = {} + i / {:g}",
                                           m.video.start_time, m.video.fps)
                             : fmt::format("from {}", *m.video.timestamps));
  const std::string camera_path = (fs::path(session.dir) / m.camera).string();
  fmt::print(
      "camera        {} ({}): {}x{}, fx {:.6g} fy {:.6g} cx "
      "{:.6g} cy {:.6g}, {} distortion coefficients\n",
      m.camera_topic ? *m.camera_topic : m.camera,
      m.camera_topic ? "first sensor_msgs/CameraInfo of the bag"
                     : camera_form(camera_path) + " form",
      session.camera.width, session.camera.height, session.camera.fx(),
      session.camera.fy(), session.camera.cx(), session.camera.cy(),
      session.camera.distortion.size());
  if (m.tag.bundle.empty()) {
    fmt::print("tag           {} id {}, {:g} m\n", m.tag.family, m.tag.id,
               m.tag.size_m);
    return;
  }
  std::string tags;
  for (const SessionManifest::BundleTag& t : m.tag.bundle) {
    tags +=
        fmt::format("{}{} ({:g} m)", tags.empty() ? "" : ", ", t.id, t.size_m);
  }
  fmt::print("tag           {} bundle of {}: {}\n", m.tag.family,
             m.tag.bundle.size(), tags);
}

void print_biotac(const Session& session) {
  const SessionManifest& m = session.manifest;
  const BiotacLog& b = session.biotac;
  std::string fingers;
  for (const auto& [finger, values] : b.pdc) {
    fingers += (fingers.empty() ? "" : " ") + finger;
  }
  const BiotacTimeline times = b.whole();  // every row, kept or not
  const double median = times.median_interval();
  fmt::print(
      "biotac        {} ({} form): {} samples, {:.3f} .. {:.3f} s on "
      "the BioTac clock, offset {} s\n",
      m.biotac.topic ? b.file : m.biotac.file,
      m.biotac.topic ? "sr_robot_msgs/BiotacAll"
      : b.ros_form   ? "rostopic -p"
      : b.mapped     ? "biotac.columns"
                     : "native",
      times.rows(), times.first(), times.last(), m.biotac.clock_offset_s);
  fmt::print(
      "              PDC of {}; {} other channels; {:.1f} Hz (median "
      "interval {:.4f} s)\n",
      fingers, b.extra_channels, median > 0 ? 1.0 / median : 0.0, median);
  const auto gaps = times.gaps();
  double largest = 0;
  for (const auto& g : gaps) largest = std::max(largest, g.t_to - g.t_from);
  if (gaps.empty()) {
    fmt::print("              no gaps\n");
  } else {
    fmt::print("              {} gaps, largest {:.3f} s\n", gaps.size(),
               largest);
  }
}

void print_pushes(const Session& session) {
  const SessionManifest& m = session.manifest;
  const PushLog& p = session.pushes;
  std::set<double> thetas, alphas;
  std::map<double, int> per_distance;
  std::set<long long> sequences;
  std::set<std::pair<double, double>> directions;
  for (const auto& push : p.pushes) {
    thetas.insert(push.theta_deg);
    alphas.insert(push.alpha_deg);
    directions.insert({push.theta_deg, push.alpha_deg});
    ++per_distance[push.distance_mm];
    sequences.insert(push.sequence);
  }
  fmt::print(
      "pushes        {}: {} pushes in {} sequences, {} directions "
      "(theta, alpha)\n",
      m.pushes_topic ? p.file : m.pushes, p.pushes.size(), sequences.size(),
      directions.size());
  fmt::print("  theta_deg   {}\n", join_numbers(thetas));
  fmt::print("  alpha_deg   {}\n", join_numbers(alphas));
  std::string distances;
  for (const auto& [d, n] : per_distance) {
    distances +=
        (distances.empty() ? "" : ", ") + fmt::format("{:g} mm x {}", d, n);
  }
  fmt::print("  distance    {}\n", distances);
  if (!p.carried_columns.empty()) {
    std::string carried;
    for (const auto& c : p.carried_columns) {
      carried += (carried.empty() ? "" : " ") + c;
    }
    fmt::print("  carried     {}\n", carried);
  }
}

void print_coverage(const Session& session) {
  const SessionManifest& m = session.manifest;
  size_t partial = 0;
  for (const auto& c : session.coverage) partial += c.fraction < 1.0;
  fmt::print(
      "coverage      push windows [{:g}, {:g}] s around t_start: {} of "
      "{} fully covered\n",
      std::min(m.timing.baseline_s[0], m.timing.window_s[0]),
      std::max(m.timing.window_s[1], m.timing.samples_s[3]),
      session.coverage.size() - partial, session.coverage.size());
  for (const auto& c : session.coverage) {
    if (c.fraction < 1.0) {
      fmt::print(
          "  push {} (line {}): window {:.3f} .. {:.3f} s only {:.1f}% "
          "covered\n",
          c.push_id, c.line, c.t_from, c.t_to, covered_percent(c.fraction));
    }
  }
}

void print_session(const Session& session) {
  print_overview(session);
  print_biotac(session);
  print_pushes(session);
  print_coverage(session);
}

}  // namespace

std::function<int()> setup_info_command(CLI::App& sub) {
  struct Options {
    std::string session;
    CommonOptions common;
  };
  auto options = std::make_shared<Options>();
  sub.add_option("SESSION", options->session,
                 "Session directory, or a ROS bag (.bag) to list its topics")
      ->required();
  add_common_options(sub, options->common);
  return [options] {
    std::error_code ec;
    if (fs::is_regular_file(options->session, ec) &&
        fs::path(options->session).extension() == ".bag") {
      return print_bag_info(options->session);
    }
    SessionOpenOptions open;
    open.biotac_margins_s = {0.0, 0.0};  // info needs the rows' statistics
    const Session session = open_session(options->session, open);
    for (const auto& warning : session.warnings) spdlog::warn("{}", warning);
    for (const auto& c : session.coverage) {
      if (c.fraction < 1.0) {
        spdlog::warn("{}:{}: push {} window only {:.1f}% inside the recording",
                     session.pushes.file, c.line, c.push_id,
                     covered_percent(c.fraction));
      }
    }
    print_session(session);
    return 0;
  };
}

}  // namespace pushlab
