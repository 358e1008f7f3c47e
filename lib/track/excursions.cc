#include "pushlab/track/excursions.h"

namespace pushlab {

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
    const bool after_run =
        s > 0 && detected_in(s - 1) > max_frames && split_by_jump(s - 1, s);
    const bool before_run = s + 1 < segments.size() &&
                            detected_in(s + 1) > max_frames &&
                            split_by_jump(s, s + 1);
    if (after_run || before_run) excursions.push_back(s);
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
