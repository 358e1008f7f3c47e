#include "pushlab/features/disturbance_segments.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "pushlab/io/input_error.h"
#include "pushlab/stats/pointwise.h"

namespace pushlab {
namespace {

struct Scheduled {
  const PushCommand* command;
  const PushCurves* series;
  // t_rel at which the next push's series starts (its own segment ends).
  double until_rel = INFINITY;
};

bool same_command(const PushCommand& a, const PushCommand& b) {
  return a.theta_deg == b.theta_deg && a.alpha_deg == b.alpha_deg &&
         a.distance_mm == b.distance_mm;
}

// Channel c of push `p` at each instant of `grid` (missing where its series
// has none).
GridCurve on_grid(const Scheduled& p, size_t c, const std::vector<long>& grid) {
  GridCurve out(grid.size());
  const std::vector<long>& own = p.series->series.grid;
  for (size_t k = 0; k < grid.size(); ++k) {
    const long i = grid[k] - own.front();
    if (i >= 0 && i < static_cast<long>(own.size()))
      out[k] = p.series->series.values[c][i];
  }
  return out;
}

// What push `p` is expected to do on its segment's grid. With enough
// repeats: the pointwise median of the other repeats (the level), and all
// repeats for the detector's median rate; else a robust local fit of the
// push's own series.
void expect(const std::vector<const Scheduled*>& repeats, const Scheduled& p,
            const SegmentSettings& settings, ResidualSegment& segment) {
  const size_t channels = segment.measured.values.size();
  if (repeats.empty()) {
    const int half_width =
        static_cast<int>(std::lround(settings.smooth_s * kSeriesRate));
    for (size_t c = 0; c < channels; ++c)
      segment.expected.push_back(
          robust_local_fit(segment.measured.values[c], half_width));
    return;
  }
  for (const Scheduled* r : repeats) {
    std::vector<GridCurve> curves;
    for (size_t c = 0; c < channels; ++c)
      curves.push_back(on_grid(*r, c, segment.measured.grid));
    segment.repeats.push_back(std::move(curves));
  }
  for (size_t c = 0; c < channels; ++c) {
    std::vector<GridCurve> others;
    for (size_t i = 0; i < repeats.size(); ++i) {
      if (repeats[i] != &p) others.push_back(segment.repeats[i][c]);
    }
    segment.expected.push_back(summarize_pointwise(others).median);
  }
}

// The repeats of p's command when there are min_repeats of them, else none.
std::vector<const Scheduled*> repeats_of(const std::vector<Scheduled>& pushes,
                                         const Scheduled& p,
                                         const SegmentSettings& settings) {
  std::vector<const Scheduled*> repeats;
  for (const Scheduled& q : pushes) {
    if (same_command(*q.command, *p.command)) repeats.push_back(&q);
  }
  if (static_cast<long>(repeats.size()) < settings.min_repeats) repeats.clear();
  return repeats;
}

// The instants of `series` before t_rel = `until_rel`.
GridSeries head_of(const GridSeries& series, double until_rel) {
  GridSeries out;
  out.values.resize(series.values.size());
  for (size_t k = 0; k < series.grid.size(); ++k) {
    if (!(series.time(k) < until_rel - 1e-9)) break;
    out.grid.push_back(series.grid[k]);
    for (size_t c = 0; c < series.values.size(); ++c)
      out.values[c].push_back(series.values[c][k]);
  }
  return out;
}

std::vector<Scheduled> schedule(const PushLog& pushes,
                                const PushSeriesTable& series) {
  std::vector<Scheduled> out;
  for (const PushCommand& p : pushes.pushes) {
    const PushCurves* s = series.find(p.push_id);
    if (!s || s->series.grid.empty()) {
      throw_in_file(series.file,
                    fmt::format("no rows for push_id {} of {}; expected every "
                                "push's series",
                                p.push_id, pushes.file));
    }
    out.push_back({&p, s});
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a.command->t_start < b.command->t_start;
  });
  for (size_t i = 0; i + 1 < out.size(); ++i) {
    out[i].until_rel = out[i + 1].command->t_start +
                       out[i + 1].series->series.time(0) -
                       out[i].command->t_start;
  }
  return out;
}

// Runs of signal instants outside every push segment, within a grasp.
double segment_end(const ResidualSegment& segment) {
  return segment.time(segment.measured.grid.size() - 1) + 1e-9;
}

// `sequences`: the manipulation sequence of each push segment.
void add_rest_segments(const SignalTable& signals,
                       const std::vector<ResidualSegment>& push_segments,
                       const std::vector<long long>& sequences,
                       std::vector<ResidualSegment>& out) {
  const GridSeries& s = signals.series;
  size_t next = 0;  // the first push segment not yet passed
  ResidualSegment rest;
  auto flush = [&](bool keep) {
    if (keep && !rest.measured.grid.empty()) out.push_back(rest);
    rest = ResidualSegment{};
    rest.measured.values.resize(s.values.size());
  };
  flush(false);
  for (size_t k = 0; k < s.grid.size(); ++k) {
    const double t = s.time(k);
    while (next < push_segments.size() && t > segment_end(push_segments[next]))
      ++next;
    const bool inside =
        next < push_segments.size() && t >= push_segments[next].time(0) - 1e-9;
    if (inside) {
      // A stretch between two pushes of different sequences is a regrasp.
      const bool regrasp = next > 0 && sequences[next - 1] != sequences[next];
      flush(!regrasp);
      continue;
    }
    rest.measured.grid.push_back(s.grid[k]);
    for (size_t c = 0; c < s.values.size(); ++c)
      rest.measured.values[c].push_back(s.values[c][k]);
  }
  flush(true);
}

}  // namespace

std::vector<ResidualSegment> disturbance_segments(
    const PushLog& pushes, const PushSeriesTable& series,
    const SignalTable& signals, const SegmentSettings& settings) {
  if (series.channels.names != signals.channels.names) {
    throw_in_file(
        series.file,
        fmt::format("channels {} differ from {}'s {}; expected the "
                    "same fingers",
                    fmt::join(series.channels.names, ","), signals.file,
                    fmt::join(signals.channels.names, ",")));
  }
  const std::vector<Scheduled> scheduled = schedule(pushes, series);
  std::vector<ResidualSegment> push_segments;
  std::vector<long long> sequences;
  for (size_t i = 0; i < scheduled.size(); ++i) {
    const Scheduled& p = scheduled[i];
    // Where its repeats' own pushes end too: beyond, their series hold the
    // next push.
    const std::vector<const Scheduled*> repeats =
        repeats_of(scheduled, p, settings);
    double until_rel = p.until_rel;
    for (const Scheduled* r : repeats)
      until_rel = std::min(until_rel, r->until_rel);
    ResidualSegment segment;
    segment.push_id = p.command->push_id;
    segment.t0 = p.command->t_start;
    segment.measured = head_of(p.series->series, until_rel);
    if (segment.measured.grid.empty()) continue;
    expect(repeats, p, settings, segment);
    push_segments.push_back(std::move(segment));
    sequences.push_back(p.command->sequence);
  }
  std::vector<ResidualSegment> out;
  add_rest_segments(signals, push_segments, sequences, out);
  out.insert(out.end(), push_segments.begin(), push_segments.end());
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a.time(0) < b.time(0);
  });
  return out;
}

}  // namespace pushlab
