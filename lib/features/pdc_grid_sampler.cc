#include "pushlab/features/pdc_grid_sampler.h"

#include <algorithm>
#include <limits>

#include "pushlab/io/session_manifest.h"

namespace pushlab {

PdcGridSampler::PdcGridSampler(long k_first, long k_last, double rate,
                               HapticOptions options, Emit emit)
    : k_next_(k_first),
      k_last_(k_last),
      rate_(rate),
      options_(options),
      emit_(std::move(emit)) {}

void PdcGridSampler::begin(const std::vector<std::string>& fingers) {
  for (const std::string& finger : finger_names()) {
    const auto it = std::find(fingers.begin(), fingers.end(), finger);
    if (it == fingers.end()) continue;
    fingers_.push_back(finger);
    from_log_.push_back(static_cast<size_t>(it - fingers.begin()));
  }
  signals_.resize(fingers_.size());
  values_.resize(fingers_.size());
}

void PdcGridSampler::row(double t, const std::vector<double>& pdc) {
  for (size_t f = 0; f < fingers_.size(); ++f) {
    signals_[f].t.push_back(t);
    signals_[f].pdc.push_back(pdc[from_log_[f]]);
  }
  // The instants this row settles: every sample within +-h of them is in,
  // and so is the first one after them (this row at the latest).
  emit_until(t);
}

void PdcGridSampler::end() {
  emit_until(std::numeric_limits<double>::infinity());
}

void PdcGridSampler::emit_until(double t_seen) {
  const double h = options_.average_half_width_s;
  bool emitted = false;
  while (k_next_ <= k_last_ && t_seen > time_of(k_next_) + h) {
    emit_next();
    emitted = true;
  }
  if (emitted) drop_passed();
}

void PdcGridSampler::emit_next() {
  const double t = time_of(k_next_);
  for (size_t f = 0; f < fingers_.size(); ++f) {
    values_[f] = pdc_at(signals_[f], t, options_);
  }
  emit_(k_next_, values_);
  ++k_next_;
}

// The rows no later instant can reach: those before the last one at or
// before t_next - h (which stays, the neighbour of an instant with no sample
// within +-h). Dropped in blocks, so each row moves a bounded number of times.
void PdcGridSampler::drop_passed() {
  if (signals_.empty()) return;
  const std::vector<double>& ts = signals_[0].t;
  const double reach = time_of(k_next_) - options_.average_half_width_s;
  const size_t lo = std::lower_bound(ts.begin(), ts.end(), reach) - ts.begin();
  const size_t drop = lo > 0 ? lo - 1 : 0;
  if (drop < 4096 || drop < ts.size() / 2) return;
  for (PdcSignal& s : signals_) {
    s.t.erase(s.t.begin(), s.t.begin() + static_cast<long>(drop));
    s.pdc.erase(s.pdc.begin(), s.pdc.begin() + static_cast<long>(drop));
  }
}

}  // namespace pushlab
