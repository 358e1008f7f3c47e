#include "pushlab/features/pdc_envelope.h"

#include <algorithm>
#include <cmath>

namespace pushlab {

void PdcEnvelope::begin(const std::vector<std::string>& fingers) {
  fingers_ = fingers;
  pdc_.assign(fingers.size(), {});
  bins_.assign(fingers.size(), {});
}

void PdcEnvelope::row(double t, const std::vector<double>& pdc) {
  if (!range_) return add(t, pdc);
  if (past_) return;
  if (t < range_->first) {
    pending_ = true;
    pending_t_ = t;
    pending_pdc_ = pdc;
    return;
  }
  if (pending_) add(pending_t_, pending_pdc_);
  pending_ = false;
  past_ = t > range_->second;
  add(t, pdc);
}

void PdcEnvelope::add(double t, const std::vector<double>& pdc) {
  if (decimated()) {
    add_to_bins(t, pdc);
    return;
  }
  t_.push_back(t);
  for (size_t f = 0; f < pdc.size(); ++f) pdc_[f].push_back(pdc[f]);
  if (t_.size() > kMaxPoints) to_bins();
}

// Bins as wide as make the samples so far fill a quarter of kMaxPoints.
void PdcEnvelope::to_bins() {
  origin_ = t_.front();
  width_ = std::max((t_.back() - t_.front()) / (kMaxPoints / 4), 1e-9);
  std::vector<double> pdc(fingers_.size());
  for (size_t i = 0; i < t_.size(); ++i) {
    for (size_t f = 0; f < fingers_.size(); ++f) pdc[f] = pdc_[f][i];
    add_to_bins(t_[i], pdc);
  }
  t_ = {};
  for (auto& v : pdc_) v = {};
}

void PdcEnvelope::add_to_bins(double t, const std::vector<double>& pdc) {
  const long k = static_cast<long>(std::floor((t - origin_) / width_));
  const bool fresh = bin_index_.empty() || bin_index_.back() != k;
  if (fresh) bin_index_.push_back(k);
  for (size_t f = 0; f < pdc.size(); ++f) {
    if (fresh) {
      bins_[f].push_back({t, pdc[f], t, pdc[f]});
      continue;
    }
    Bin& b = bins_[f].back();
    if (pdc[f] < b.low) b.low = pdc[f], b.t_low = t;
    if (pdc[f] > b.high) b.high = pdc[f], b.t_high = t;
  }
  if (2 * bin_index_.size() > kMaxPoints) halve();
}

// Bins k and k + 1 (k even) of width w become bin k / 2 of width 2 w.
void PdcEnvelope::halve() {
  width_ *= 2;
  std::vector<long> index;
  std::vector<std::vector<Bin>> bins(fingers_.size());
  for (size_t i = 0; i < bin_index_.size(); ++i) {
    const long k = static_cast<long>(std::floor(bin_index_[i] / 2.0));
    const bool fresh = index.empty() || index.back() != k;
    if (fresh) index.push_back(k);
    for (size_t f = 0; f < fingers_.size(); ++f) {
      const Bin& b = bins_[f][i];
      if (fresh) {
        bins[f].push_back(b);
        continue;
      }
      Bin& m = bins[f].back();
      if (b.low < m.low) m.low = b.low, m.t_low = b.t_low;
      if (b.high > m.high) m.high = b.high, m.t_high = b.t_high;
    }
  }
  bin_index_ = std::move(index);
  bins_ = std::move(bins);
}

PdcSignal PdcEnvelope::points(const std::string& finger) const {
  PdcSignal out;
  const auto it = std::find(fingers_.begin(), fingers_.end(), finger);
  if (it == fingers_.end()) return out;
  const size_t f = static_cast<size_t>(it - fingers_.begin());
  if (!decimated()) {
    out.t = t_;
    out.pdc = pdc_[f];
    return out;
  }
  for (const Bin& b : bins_[f]) {
    const bool low_first = b.t_low <= b.t_high;
    out.t.push_back(low_first ? b.t_low : b.t_high);
    out.pdc.push_back(low_first ? b.low : b.high);
    if (b.t_low == b.t_high) continue;
    out.t.push_back(low_first ? b.t_high : b.t_low);
    out.pdc.push_back(low_first ? b.high : b.low);
  }
  return out;
}

}  // namespace pushlab
