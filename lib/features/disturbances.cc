#include "pushlab/features/disturbances.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "pushlab/io/input_error.h"
#include "pushlab/stats/robust.h"

namespace pushlab {
namespace {

using Curves = std::vector<GridCurve>;  // one per channel

// A run of instants of one channel whose rate is sudden.
struct Run {
  size_t channel = 0;
  long first = 0, last = 0;
};

void check_settings(const DisturbanceSettings& s) {
  const double min_lag = 1.0 / kSeriesRate;
  if (!(s.lag_s >= min_lag && s.lag_s <= 5))
    throw SettingError::of("lag_s", "expected 0.02..5 s");
  if (!(s.threshold_sd > 0) || !(s.band_sd > 0))
    throw SettingError({"threshold_sd", "band_sd"},
                       "{0} and {1}: expected > 0");
  if (!(s.merge_s >= 0) || !(s.pre_s > 0) || !(s.trend_s > 0) ||
      !(s.hold_s >= 0) || !(s.post_s > 0) || !(s.phase_s >= 0))
    throw SettingError(
        {"merge_s", "pre_s", "trend_s", "hold_s", "post_s", "phase_s"},
        "{0}, {1}, {2}, {3}, {4} and {5}: expected positive durations");
  if (!(s.settle_fraction >= 0 && s.settle_fraction < 1) ||
      !(s.attitude_back_deg > 0))
    throw SettingError({"settle_fraction", "attitude_back_deg"},
                       "{0}: expected 0..1, {1}: expected > 0");
}

long instants(double seconds) { return std::lround(seconds * kSeriesRate); }

// Measured minus expected (or the measured value itself against a flat
// signal), missing where either is.
GridCurve residual_of(const ResidualSegment& segment, size_t channel) {
  const GridCurve& measured = segment.measured.values[channel];
  const bool flat =
      segment.expected.empty() || segment.expected[channel].empty();
  GridCurve r(measured.size());
  for (size_t k = 0; k < measured.size(); ++k) {
    if (!measured[k]) continue;
    if (flat) {
      r[k] = measured[k];
    } else if (segment.expected[channel][k]) {
      r[k] = *measured[k] - *segment.expected[channel][k];
    }
  }
  return r;
}

// The centred rate over +-lag instants.
GridCurve rate_of(const GridCurve& r, long lag) {
  GridCurve z(r.size());
  const double span = 2.0 * static_cast<double>(lag) / kSeriesRate;
  const long n = static_cast<long>(r.size());
  for (long k = lag; k + lag < n; ++k) {
    if (r[k - lag] && r[k + lag]) z[k] = (*r[k + lag] - *r[k - lag]) / span;
  }
  return z;
}

// The rate of the residual: the measured rate minus the median rate of the
// repeats where they are given, else the rate of the residual itself.
GridCurve residual_rate(const ResidualSegment& segment, size_t channel,
                        const GridCurve& residual, long lag) {
  if (segment.repeats.empty()) return rate_of(residual, lag);
  std::vector<GridCurve> rates;
  for (const auto& repeat : segment.repeats)
    rates.push_back(rate_of(repeat[channel], lag));
  const GridCurve expected = summarize_pointwise(rates).median;
  GridCurve z = rate_of(segment.measured.values[channel], lag);
  for (size_t k = 0; k < z.size(); ++k) {
    if (z[k] && expected[k]) {
      z[k] = *z[k] - *expected[k];
    } else {
      z[k].reset();
    }
  }
  return z;
}

std::optional<double> window_median(const GridCurve& r, long from, long to) {
  std::vector<double> values;
  for (long k = std::max(0L, from); k < std::min<long>(to, r.size()); ++k) {
    if (r[k]) values.push_back(*r[k]);
  }
  return median(std::move(values));
}

// Runs of sudden rates in one segment, all channels, by start.
std::vector<Run> sudden_runs(const Curves& rates, const Curves& thresholds) {
  std::vector<Run> runs;
  for (size_t c = 0; c < rates.size(); ++c) {
    const long n = static_cast<long>(rates[c].size());
    for (long k = 0; k < n; ++k) {
      const auto& z = rates[c][k];
      const auto& threshold = thresholds[c][k];
      if (!z || !threshold || !(std::fabs(*z) > *threshold)) continue;
      if (!runs.empty() && runs.back().channel == c &&
          runs.back().last == k - 1) {
        runs.back().last = k;
      } else {
        runs.push_back({c, k, k});
      }
    }
  }
  std::stable_sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) {
    return a.first < b.first;
  });
  return runs;
}

// The disturbances of one segment: its fingers' sudden runs, inside a push
// all of them (what follows the first is its consequence: a slip, a contact
// that does not relax), outside a push those within `merge` instants of
// each other. Attitude runs within `merge` of a group join it; the others
// go to `attitude_only`.
std::vector<std::vector<Run>> group_runs(const std::vector<Run>& runs,
                                         size_t attitude, bool whole_segment,
                                         long merge,
                                         std::vector<Run>& attitude_only) {
  std::vector<std::vector<Run>> groups;
  std::vector<std::pair<long, long>> spans;
  for (const Run& run : runs) {
    if (run.channel >= attitude) continue;
    if (groups.empty() ||
        (!whole_segment && run.first > spans.back().second + merge)) {
      groups.push_back({run});
      spans.push_back({run.first, run.last});
    } else {
      groups.back().push_back(run);
      spans.back().second = std::max(spans.back().second, run.last);
    }
  }
  for (const Run& run : runs) {
    if (run.channel < attitude) continue;
    size_t g = 0;
    while (g < groups.size() && !(run.last >= spans[g].first - merge &&
                                  run.first <= spans[g].second + merge))
      ++g;
    if (g < groups.size()) {
      groups[g].push_back(run);
    } else {
      attitude_only.push_back(run);
    }
  }
  return groups;
}

// The residual's course just before a sudden change: the least-squares
// line through the `count` instants before `to` (a push's residual need not
// be flat there), or flat at `fallback` with fewer than two values.
struct Trend {
  double level = 0, slope = 0;  // at instant `at`, per instant
  long at = 0;
  double operator()(long k) const {
    return level + slope * static_cast<double>(k - at);
  }
};

Trend trend_before(const GridCurve& r, long to, long count, double fallback) {
  double n = 0, sk = 0, sv = 0, skk = 0, skv = 0;
  for (long k = std::max(0L, to - count); k < std::min<long>(to, r.size());
       ++k) {
    if (!r[k]) continue;
    const double x = static_cast<double>(k - to);
    n += 1;
    sk += x;
    sv += *r[k];
    skk += x * x;
    skv += x * *r[k];
  }
  Trend t;
  t.at = to;
  t.level = fallback;
  const double det = n * skk - sk * sk;
  if (n < 2 || !(det > 0)) return t;
  t.slope = (n * skv - sk * sv) / det;
  t.level = (sv - t.slope * sk) / n;
  return t;
}

// The earliest instant from which the residual stays off its course before
// (beyond band) up to its peak, searched from `lag` instants before the
// first sudden rate.
long departure(const GridCurve& r, const Trend& before, double band, long first,
               long peak, long lag) {
  long onset = peak;
  for (long k = peak; k >= std::max(0L, first - lag); --k) {
    if (!r[k] || !(std::fabs(*r[k] - before(k)) > band)) break;
    onset = k;
  }
  return onset;
}

// The signed deviation from pre of largest magnitude in [from, to], and
// where it is.
std::pair<std::optional<double>, long> peak_of(const GridCurve& r, double pre,
                                               long from, long to) {
  std::optional<double> best;
  long at = from;
  for (long k = from; k <= to; ++k) {
    if (r[k] && (!best || std::fabs(*r[k] - pre) > std::fabs(*best))) {
      best = *r[k] - pre;
      at = k;
    }
  }
  return {best, at};
}

// The first instant at or after `from` from which the residual stays within
// pre +- band for `hold` instants (or to the segment's end); -1 if none.
long back_within(const GridCurve& r, double pre, double band, long from,
                 long hold) {
  const long n = static_cast<long>(r.size());
  long start = -1;
  for (long k = from; k < n; ++k) {
    if (r[k] && std::fabs(*r[k] - pre) <= band) {
      if (start < 0) start = k;
      if (k - start >= hold) return start;
    } else {
      start = -1;
    }
  }
  return start;
}

// Rotation angle of the attitude deviation (the norm of the three angle
// deviations: the angle between the two attitudes to first order).
std::optional<double> attitude_norm(const std::vector<std::optional<double>>& d,
                                    size_t attitude) {
  double sum = 0;
  for (size_t a = attitude; a < attitude + 3; ++a) {
    if (!d[a]) return std::nullopt;
    sum += *d[a] * *d[a];
  }
  return std::sqrt(sum);
}

class Characterizer {
 public:
  Characterizer(const SeriesChannels& channels,
                const std::vector<std::string>& roles,
                const std::vector<ChannelNoise>& noise,
                const DisturbanceSettings& settings)
      : channels_(channels), roles_(roles), noise_(noise), s_(settings) {}

  Disturbance operator()(size_t segment_index, const ResidualSegment& segment,
                         const Curves& residual,
                         const std::vector<Run>& runs) const;

 private:
  double band(size_t c) const {
    return s_.band_sd * noise_[c].level_sd.value_or(0);
  }
  void recovery(const Curves& residual, const std::vector<long>& peak_at,
                const GridCurve& attitude, long attitude_at, long onset,
                const ResidualSegment& segment, Disturbance& d) const;
  GridCurve attitude_deviation(
      const Curves& residual,
      const std::vector<std::optional<double>>& pre) const;
  void offsets(const ResidualSegment& segment, const Curves& residual,
               long after, Disturbance& d) const;

  const SeriesChannels& channels_;
  const std::vector<std::string>& roles_;
  const std::vector<ChannelNoise>& noise_;
  const DisturbanceSettings& s_;
};

Disturbance Characterizer::operator()(size_t segment_index,
                                      const ResidualSegment& segment,
                                      const Curves& residual,
                                      const std::vector<Run>& runs) const {
  const size_t nc = channels_.names.size();
  const long lag = instants(s_.lag_s);
  const long n = static_cast<long>(segment.measured.grid.size());
  Disturbance d;
  d.segment = segment_index;
  d.push_id = segment.push_id;
  d.felt.assign(nc, false);
  std::vector<long> first(nc, n);
  long end = 0, seed = n;  // seed: the first finger's sudden change
  for (const Run& run : runs) {
    d.felt[run.channel] = true;
    first[run.channel] = std::min(first[run.channel], run.first);
    end = std::max(end, run.last);
    if (run.channel < channels_.attitude) seed = std::min(seed, run.first);
  }
  end = std::min(n - 1, end + lag);
  const long a = std::max(0L, seed - lag);
  d.pre.assign(nc, std::nullopt);
  for (size_t c = 0; c < nc; ++c) {
    d.pre[c] = window_median(residual[c], a - instants(s_.pre_s), a);
    if (!d.pre[c]) d.pre[c] = window_median(residual[c], 0, a + 1);
  }
  // Onset: the earliest departure among the fingers that felt it (the
  // PDC at 100 Hz; the tracked attitude lags, Fig. 4.37).
  long onset = n;
  for (size_t c = 0; c < channels_.attitude; ++c) {
    if (!d.felt[c] || !d.pre[c]) continue;
    const long peak = peak_of(residual[c], *d.pre[c], first[c], end).second;
    const long from = std::max(0L, first[c] - lag);
    const Trend before =
        trend_before(residual[c], from, instants(s_.trend_s), *d.pre[c]);
    onset = std::min(
        onset, departure(residual[c], before, band(c), first[c], peak, lag));
  }
  if (onset == n) onset = seed;
  d.t = segment.time(onset);
  d.t_end = segment.time(end);
  d.peak.assign(nc, std::nullopt);
  std::vector<long> peak_at(nc, onset);
  for (size_t c = 0; c < nc; ++c) {
    if (!d.pre[c]) continue;
    std::tie(d.peak[c], peak_at[c]) =
        peak_of(residual[c], *d.pre[c], onset, end);
  }
  // The attitude's deviation: at each instant the norm of the three.
  const GridCurve attitude = attitude_deviation(residual, d.pre);
  const auto [attitude_peak, attitude_at] = peak_of(attitude, 0, onset, end);
  d.peak_attitude_deg = attitude_peak;
  for (size_t f = 0; f < channels_.fingers.size(); ++f) {
    if (d.felt[f]) d.fingers.push_back(channels_.fingers[f]);
  }
  recovery(residual, peak_at, attitude, attitude_at, onset, segment, d);
  offsets(segment, residual, onset, d);
  return d;
}

// Every channel that felt it back within max(band, settle_fraction |peak|)
// of its level before, for hold_s.
// The norm of the three angles' deviations from their levels before.
GridCurve Characterizer::attitude_deviation(
    const Curves& residual,
    const std::vector<std::optional<double>>& pre) const {
  const size_t a = channels_.attitude;
  GridCurve out(residual[a].size());
  for (size_t k = 0; k < out.size(); ++k) {
    std::vector<std::optional<double>> dev(channels_.names.size());
    for (size_t c = a; c < a + 3; ++c) {
      if (residual[c][k] && pre[c]) dev[c] = *residual[c][k] - *pre[c];
    }
    out[k] = attitude_norm(dev, a);
  }
  return out;
}

// Every finger that felt it back within max(band, settle_fraction |peak|)
// of its level before, and the attitude (when it changed suddenly) within
// the same of its deviation, for hold_s.
void Characterizer::recovery(const Curves& residual,
                             const std::vector<long>& peak_at,
                             const GridCurve& attitude, long attitude_at,
                             long onset, const ResidualSegment& segment,
                             Disturbance& d) const {
  const long hold = instants(s_.hold_s);
  long latest = onset;
  for (size_t c = 0; c < channels_.attitude; ++c) {
    if (!d.felt[c]) continue;
    if (!d.pre[c] || !d.peak[c]) return;
    const double tolerance =
        std::max(band(c), s_.settle_fraction * std::fabs(*d.peak[c]));
    const long back =
        back_within(residual[c], *d.pre[c], tolerance, peak_at[c], hold);
    if (back < 0) return;
    latest = std::max(latest, back);
  }
  const size_t a = channels_.attitude;
  if (d.felt[a] || d.felt[a + 1] || d.felt[a + 2]) {
    if (!d.peak_attitude_deg) return;
    const double band_norm = std::hypot(band(a), band(a + 1), band(a + 2));
    const double tolerance =
        std::max(band_norm, s_.settle_fraction * *d.peak_attitude_deg);
    const long back = back_within(attitude, 0, tolerance, attitude_at, hold);
    if (back < 0) return;
    latest = std::max(latest, back);
  }
  d.recovery_s = segment.time(latest) - d.t;
}

// The level of the segment's last post_s (when it begins after the onset,
// `after`: what the disturbance left at the end of its stretch, a slip's
// offset still growing there included) against the level before; the
// grasp held when the attitude came back within attitude_back_deg and no
// support finger was left pressing less than before (beyond its band).
void Characterizer::offsets(const ResidualSegment& segment,
                            const Curves& residual, long after,
                            Disturbance& d) const {
  const size_t nc = channels_.names.size();
  const long n = static_cast<long>(residual.front().size());
  const long from = n - instants(s_.post_s);
  // Inside a push the reference is the residual before the push started
  // (t_rel < 0): at its end the push is expected back where it began,
  // whatever its course differed from its repeats' before the disturbance.
  long before_push = 0;
  if (segment.push_id) {
    while (before_push < n && segment.measured.grid[before_push] < 0)
      ++before_push;
  }
  d.offset.assign(nc, std::nullopt);
  if (from <= after) return;
  for (size_t c = 0; c < nc; ++c) {
    const auto level = window_median(residual[c], from, n);
    auto reference = window_median(residual[c], 0, before_push);
    if (!reference) reference = d.pre[c];
    if (level && reference) d.offset[c] = *level - *reference;
  }
  d.offset_attitude_deg = attitude_norm(d.offset, channels_.attitude);
  if (!d.offset_attitude_deg) return;
  bool held = *d.offset_attitude_deg <= s_.attitude_back_deg;
  for (size_t f = 0; f < channels_.fingers.size(); ++f) {
    if (f >= roles_.size() || roles_[f] == "push" || !d.offset[f]) continue;
    const double tolerance = std::max(
        band(f), s_.settle_fraction * std::fabs(d.peak[f].value_or(0)));
    if (*d.offset[f] < -tolerance) held = false;
  }
  d.held = held;
}

std::vector<ChannelNoise> channel_noise(const SeriesChannels& channels,
                                        const std::vector<Curves>& rates,
                                        const DisturbanceSettings& s) {
  std::vector<ChannelNoise> noise;
  const double lag_s = static_cast<double>(instants(s.lag_s)) / kSeriesRate;
  for (size_t c = 0; c < channels.names.size(); ++c) {
    std::vector<double> values;
    for (const Curves& segment : rates) {
      for (const auto& z : segment[c]) {
        if (z) values.push_back(*z);
      }
    }
    ChannelNoise cn;
    cn.channel = channels.names[c];
    cn.n = static_cast<long>(values.size());
    cn.rate_sd = robust_sd(values);
    if (cn.rate_sd) {
      cn.threshold = s.threshold_sd * *cn.rate_sd;
      cn.level_sd = std::sqrt(2.0) * lag_s * *cn.rate_sd;
    }
    noise.push_back(cn);
  }
  return noise;
}

// Each instant's threshold: threshold_sd x the channel's rate sd, and inside
// a push no less than threshold_sd x the robust sd of every push's rates
// within +-phase_s of the same t_rel (the tracking is noisier while the
// object moves; repeats differ most where the PDC changes fastest).
std::vector<Curves> instant_thresholds(
    const std::vector<ResidualSegment>& segments,
    const std::vector<Curves>& rates, std::vector<ChannelNoise>& noise,
    const DisturbanceSettings& s) {
  const long half = instants(s.phase_s);
  std::vector<Curves> out;
  for (size_t c = 0; c < noise.size(); ++c) {
    std::map<long, std::vector<double>> by_phase;
    for (size_t i = 0; i < segments.size(); ++i) {
      if (!segments[i].push_id) continue;
      for (size_t k = 0; k < rates[i][c].size(); ++k) {
        if (rates[i][c][k])
          by_phase[segments[i].measured.grid[k]].push_back(*rates[i][c][k]);
      }
    }
    std::map<long, double> phase_sd;
    for (const auto& [g, unused] : by_phase) {
      std::vector<double> pooled;
      for (auto it = by_phase.lower_bound(g - half);
           it != by_phase.end() && it->first <= g + half; ++it)
        pooled.insert(pooled.end(), it->second.begin(), it->second.end());
      phase_sd[g] = robust_sd(pooled).value_or(0);
      noise[c].phase_rate_sd_max =
          std::max(noise[c].phase_rate_sd_max.value_or(0), phase_sd[g]);
    }
    for (size_t i = 0; i < segments.size(); ++i) {
      if (out.size() <= i) out.emplace_back(noise.size());
      GridCurve& t = out[i][c];
      t.assign(rates[i][c].size(), std::nullopt);
      if (!noise[c].rate_sd) continue;
      for (size_t k = 0; k < t.size(); ++k) {
        double sd = *noise[c].rate_sd;
        if (segments[i].push_id)
          sd = std::max(sd, phase_sd[segments[i].measured.grid[k]]);
        t[k] = s.threshold_sd * sd;
      }
    }
  }
  return out;
}

}  // namespace

DisturbanceReport find_disturbances(
    const SeriesChannels& channels, const std::vector<std::string>& roles,
    const std::vector<ResidualSegment>& segments,
    const DisturbanceSettings& settings) {
  check_settings(settings);
  const long lag = instants(settings.lag_s);
  std::vector<Curves> residuals, rates;
  for (const ResidualSegment& segment : segments) {
    if (segment.measured.values.size() != channels.names.size())
      throw std::invalid_argument("find_disturbances: segment channels");
    Curves residual, rate;
    for (size_t c = 0; c < channels.names.size(); ++c) {
      residual.push_back(residual_of(segment, c));
      rate.push_back(residual_rate(segment, c, residual.back(), lag));
    }
    residuals.push_back(std::move(residual));
    rates.push_back(std::move(rate));
  }
  DisturbanceReport report;
  report.noise = channel_noise(channels, rates, settings);
  const std::vector<Curves> thresholds =
      instant_thresholds(segments, rates, report.noise, settings);
  const Characterizer characterize(channels, roles, report.noise, settings);
  for (size_t i = 0; i < segments.size(); ++i) {
    std::vector<Run> attitude_only;
    const auto groups =
        group_runs(sudden_runs(rates[i], thresholds[i]), channels.attitude,
                   segments[i].push_id.has_value(), instants(settings.merge_s),
                   attitude_only);
    for (const auto& group : groups) {
      Disturbance d = characterize(i, segments[i], residuals[i], group);
      for (const Run& run : group) {
        if (run.channel >= channels.attitude) continue;
        for (long k = run.first; k <= run.last; ++k) {
          d.strength =
              std::max(d.strength, std::fabs(*rates[i][run.channel][k]) /
                                       *thresholds[i][run.channel][k]);
        }
      }
      report.disturbances.push_back(std::move(d));
    }
    for (const Run& run : attitude_only) {
      SuddenChange change;
      change.t = segments[i].time(run.first);
      change.channel = channels.names[run.channel];
      change.duration_s =
          static_cast<double>(run.last - run.first + 1) / kSeriesRate;
      for (long k = run.first; k <= run.last; ++k)
        change.rate =
            std::max(change.rate, std::fabs(*rates[i][run.channel][k]));
      report.attitude_only.push_back(change);
    }
  }
  std::stable_sort(
      report.disturbances.begin(), report.disturbances.end(),
      [](const Disturbance& a, const Disturbance& b) { return a.t < b.t; });
  std::stable_sort(
      report.attitude_only.begin(), report.attitude_only.end(),
      [](const SuddenChange& a, const SuddenChange& b) { return a.t < b.t; });
  return report;
}

}  // namespace pushlab
