#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "pushlab/haptic/haptic_features.h"
#include "pushlab/io/biotac_log.h"

namespace pushlab {

// Each finger's PDC at the instants t = k / rate, k_first <= k <= k_last, by
// the instant rule of pdc_at, from a log that streams past: it holds only
// the rows within reach of the next instant (the +-25 ms average and the
// neighbours either side), so a log of any length samples in flat memory.
class PdcGridSampler : public BiotacRowSink {
 public:
  // Called once per instant, in order; pdc in fingers() order.
  using Emit =
      std::function<void(long k, const std::vector<std::optional<double>>&)>;
  PdcGridSampler(long k_first, long k_last, double rate, HapticOptions options,
                 Emit emit);

  // The log's fingers in th ff mf rf lf order (after begin()).
  const std::vector<std::string>& fingers() const { return fingers_; }

  void begin(const std::vector<std::string>& fingers) override;
  void row(double t, const std::vector<double>& pdc) override;
  void end() override;

 private:
  double time_of(long k) const { return static_cast<double>(k) / rate_; }
  void emit_until(double t_seen);  // the instants the rows so far settle
  void emit_next();
  void drop_passed();

  long k_next_;
  long k_last_;
  double rate_;
  HapticOptions options_;
  Emit emit_;
  std::vector<std::string> fingers_;
  std::vector<size_t> from_log_;    // fingers_[i] is the log's from_log_[i]
  std::vector<PdcSignal> signals_;  // the rows within reach, per finger
  std::vector<std::optional<double>> values_;
};

}  // namespace pushlab
