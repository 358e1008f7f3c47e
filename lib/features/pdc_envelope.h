#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pushlab/haptic/haptic_features.h"
#include "pushlab/io/biotac_log.h"

namespace pushlab {

// Each finger's PDC over the whole session for a figure, in bounded memory:
// every sample while there are at most kMaxPoints, then per bin of time the
// lowest and the highest sample (in the order they came), the bins twice as
// wide whenever there are more than kMaxPoints / 2. A line through these
// points covers what a line through every sample covers at a figure's
// resolution (kMaxPoints / 2 bins is many per pixel).
class PdcEnvelope : public BiotacRowSink {
 public:
  static constexpr size_t kMaxPoints = 65536;

  // Only the rows in `range` (session clock, the figure's time axis) and the
  // one either side of it, so that the lines run to the axis' ends: the
  // bins then cover what is drawn, however long the log runs past it.
  explicit PdcEnvelope(
      std::optional<std::pair<double, double>> range = std::nullopt)
      : range_(range) {}

  void begin(const std::vector<std::string>& fingers) override;
  void row(double t, const std::vector<double>& pdc) override;
  void end() override {}

  // The points of `finger` (session clock), empty for one the log lacks.
  PdcSignal points(const std::string& finger) const;
  bool decimated() const { return width_ > 0; }

 private:
  struct Bin {
    double t_low, low, t_high, high;
  };
  void to_bins();
  void add_to_bins(double t, const std::vector<double>& pdc);
  void halve();

  void add(double t, const std::vector<double>& pdc);

  std::optional<std::pair<double, double>> range_;
  bool pending_ = false;  // the last row before the range, until it begins
  double pending_t_ = 0;
  std::vector<double> pending_pdc_;
  bool past_ = false;  // the first row after the range came
  std::vector<std::string> fingers_;
  std::vector<double> t_;                 // every sample, until decimated
  std::vector<std::vector<double>> pdc_;  // per finger
  double origin_ = 0;
  double width_ = 0;  // 0: not decimated
  std::vector<long> bin_index_;
  std::vector<std::vector<Bin>> bins_;  // per finger, aligned with bin_index_
};

}  // namespace pushlab
