#include "pushlab/io/biotac_rows.h"

#include <fmt/format.h>

#include <algorithm>

#include "pushlab/io/input_error.h"

namespace pushlab {

BiotacRows::BiotacRows(BiotacLog& log, const BiotacReadOptions& options)
    : log_(log), options_(options) {
  if (!options.keep) return;
  merged_ = *options.keep;
  std::sort(merged_.begin(), merged_.end());
  std::vector<std::pair<double, double>> out;
  for (const auto& w : merged_) {
    if (!out.empty() && w.first <= out.back().second) {
      out.back().second = std::max(out.back().second, w.second);
    } else {
      out.push_back(w);
    }
  }
  merged_ = std::move(out);
  windows_ = &merged_;
}

void BiotacRows::set_channels(const std::vector<std::string>& names,
                              const std::vector<std::string>& pdc_fingers) {
  channels_set_ = true;
  std::vector<std::pair<std::string, size_t>> pdc;  // sorted as log.pdc
  for (size_t k = 0; k < names.size(); ++k) {
    if (pdc_fingers[k].empty()) {
      ++log_.extra_channels;
      stored_.push_back(keeps_all() ? &log_.extra[names[k]] : nullptr);
    } else {
      stored_.push_back(&log_.pdc[pdc_fingers[k]]);
      pdc.push_back({pdc_fingers[k], k});
    }
  }
  std::sort(pdc.begin(), pdc.end());
  std::vector<std::string> fingers;
  for (const auto& [finger, k] : pdc) {
    fingers.push_back(finger);
    pdc_channels_.push_back(k);
  }
  sink_pdc_.resize(pdc_channels_.size());
  for (BiotacRowSink* sink : options_.sinks) sink->begin(fingers);
}

bool BiotacRows::inside(double t_session) {
  const auto& w = *windows_;
  while (window_ < w.size() && w[window_].second < t_session) ++window_;
  return window_ < w.size() && w[window_].first <= t_session;
}

void BiotacRows::store(double t, const std::vector<double>& values) {
  log_.t.push_back(t);
  for (size_t k = 0; k < stored_.size(); ++k) {
    if (stored_[k]) stored_[k]->push_back(values[k]);
  }
}

void BiotacRows::throw_streamed_problem(const std::string& path) const {
  if (log_.timeline.rows() < 2) {
    throw_in_file(path, fmt::format("expected at least 2 samples, got {}",
                                    log_.timeline.rows()));
  }
  throw_at_line(path, first_time_problem_line_,
                first_time_problem_ +
                    " (the first such line; a log this long is not read "
                    "again whole to list every problem)");
}

void BiotacRows::add(double t, const std::vector<double>& values, long line) {
  log_.timeline.add(t);
  if (have_last_ && !(t > last_t_) && times_increase_) {
    times_increase_ = false;
    const bool repeats = t == last_t_;
    first_time_problem_line_ = line;
    first_time_problem_ = fmt::format(
        "time {} s {} the previous sample's {} s (line {}); expected strictly "
        "increasing times",
        t, repeats ? "repeats" : "goes back before", last_t_, last_line_);
  }
  have_last_ = true;
  last_t_ = t;
  last_line_ = line;
  if (keeps_all()) {
    store(t, values);
    lines_.push_back(line);
  }
  // A log whose times go back fails when read whole; until then nothing
  // downstream should see them out of order.
  if (!times_increase_) return;
  const double t_session = t + options_.clock_offset_s;
  for (size_t j = 0; j < pdc_channels_.size(); ++j) {
    sink_pdc_[j] = values[pdc_channels_[j]];
  }
  for (BiotacRowSink* sink : options_.sinks) sink->row(t_session, sink_pdc_);
  if (keeps_all()) return;
  const bool in = inside(t_session);
  if (in || keep_next_) {
    if (in && pending_ && !last_kept_) store(pending_t_, pending_values_);
    store(t, values);
    pending_ = false;
    last_kept_ = true;
    keep_next_ = in;
  } else {
    pending_ = true;
    pending_t_ = t;
    pending_values_ = values;
    last_kept_ = false;
  }
}

void BiotacRows::finish() {
  for (BiotacRowSink* sink : options_.sinks) sink->end();
}

void replay_rows(const BiotacLog& log, double clock_offset_s,
                 const std::vector<BiotacRowSink*>& sinks) {
  std::vector<std::string> fingers;
  for (const auto& [finger, values] : log.pdc) fingers.push_back(finger);
  for (BiotacRowSink* sink : sinks) sink->begin(fingers);
  std::vector<double> pdc(fingers.size());
  for (size_t i = 0; i < log.t.size(); ++i) {
    size_t j = 0;
    for (const auto& [finger, values] : log.pdc) pdc[j++] = values[i];
    for (BiotacRowSink* sink : sinks) sink->row(log.t[i] + clock_offset_s, pdc);
  }
  for (BiotacRowSink* sink : sinks) sink->end();
}

}  // namespace pushlab
