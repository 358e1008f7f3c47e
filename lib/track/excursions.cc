#include "pushlab/track/excursions.h"

#include <Eigen/Geometry>
#include <cmath>

namespace pushlab {
namespace {

// Whether frame f lies on the way from a to b: within the jump limits of
// the pose interpolated at its time (geodesic in rotation, linear in
// position). A camera or object moving fast splits the track at every
// frame but keeps its frames on the way; an excursion (a finger pulling the
// corners) leaves the way and comes back.
bool on_the_way(const TrackedFrame& a, const TrackedFrame& f,
                const TrackedFrame& b, const SmoothingOptions& options) {
  const double span = b.t - a.t;
  if (!(span > 0)) return false;
  const double tau = (f.t - a.t) / span;
  const Eigen::AngleAxisd ab(a.rotation.transpose() * b.rotation);
  const Eigen::Matrix3d expected =
      a.rotation * Eigen::AngleAxisd(tau * ab.angle(), ab.axis()).matrix();
  const double off_deg =
      Eigen::AngleAxisd(expected.transpose() * f.rotation).angle() * 180 / M_PI;
  const double off_mm =
      1000 *
      (f.position_m - (a.position_m + tau * (b.position_m - a.position_m)))
          .norm();
  return off_deg <= options.max_jump_deg && off_mm <= options.max_jump_mm;
}

}  // namespace

long reject_excursions(std::vector<TrackedFrame>& frames,
                       const SmoothingOptions& options, size_t max_frames) {
  const auto segments = track_segments(frames, options);
  auto detected_in = [&](size_t s) {
    size_t n = 0;
    for (size_t i = segments[s].first; i < segments[s].second; ++i) {
      n += frames[i].detected;
    }
    return n;
  };
  // Segments end and begin at detected frames, so consecutive segments
  // closer than max_gap_s were split by a jump.
  auto split_by_jump = [&](size_t a, size_t b) {
    return frames[segments[b].first].t - frames[segments[a].second - 1].t <=
           options.max_gap_s;
  };
  std::vector<size_t> excursions;
  for (size_t s = 0; s < segments.size(); ++s) {
    if (detected_in(s) > max_frames) continue;
    const bool joined_before = s > 0 && split_by_jump(s - 1, s);
    const bool joined_after =
        s + 1 < segments.size() && split_by_jump(s, s + 1);
    const bool after_run = joined_before && detected_in(s - 1) > max_frames;
    const bool before_run = joined_after && detected_in(s + 1) > max_frames;
    bool excursion = false;
    if (after_run && before_run) {
      // Between two runs, only a run off the way from one to the other.
      const TrackedFrame& a = frames[segments[s - 1].second - 1];
      const TrackedFrame& b = frames[segments[s + 1].first];
      for (size_t i = segments[s].first; i < segments[s].second; ++i) {
        excursion = excursion || (frames[i].detected &&
                                  !on_the_way(a, frames[i], b, options));
      }
    } else {
      // A run, the excursion, then the tag lost (or found, the excursion,
      // a run). Beside another short segment it is a fast move going on.
      excursion =
          (after_run && !joined_after) || (before_run && !joined_before);
    }
    if (excursion) excursions.push_back(s);
  }
  long rejected = 0;
  for (size_t s : excursions) {
    for (size_t i = segments[s].first; i < segments[s].second; ++i) {
      if (!frames[i].detected) continue;
      const long frame = frames[i].frame;
      const double t = frames[i].t;
      frames[i] = TrackedFrame{};
      frames[i].frame = frame;
      frames[i].t = t;
      ++rejected;
    }
  }
  return rejected;
}

}  // namespace pushlab
