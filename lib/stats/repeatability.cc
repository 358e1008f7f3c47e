#include "pushlab/stats/repeatability.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "pushlab/stats/angles.h"
#include "pushlab/stats/student_t.h"
#include "pushlab/stats/summary.h"

namespace pushlab {
namespace {

// The CV bands of the verdict: "repeats within" the first that holds.
constexpr std::array<double, 3> kCvBands{0.05, 0.10, 0.25};

std::optional<double> feature_value(const PushRow& row, size_t index) {
  switch (index) {
    case 0:
      return row.pk1;
    case 1:
      return row.pk2;
    case 2:
      return row.pk3;
    case 3:
      return row.pk4;
    case 4:
    case 5:
    case 6:
      if (!row.vr) return std::nullopt;
      return (*row.vr)[index - 4];
    case 7:
      return row.delta_deg;
    default:
      return row.trans_mm;
  }
}

std::string command_text(const CommandRepeatability& c) {
  return fmt::format("(theta, alpha) = ({:g}, {:g}) deg, P_l = {:g} mm",
                     c.theta_deg, c.alpha_deg, c.distance_mm);
}

std::string percent(double cv) { return fmt::format("{:.3g} %", 100 * cv); }

}  // namespace

const std::vector<RepeatabilityFeature>& repeatability_features() {
  // pushlab check: pk1..pk3 0.5 counts/s, pk4 2 counts, V_r 1 deg,
  // delta 0.1 deg, trans 0.3 mm.
  static const std::vector<RepeatabilityFeature> features{
      {"pk1", "counts/s", 0.5},
      {"pk2", "counts/s", 0.5},
      {"pk3", "counts/s", 0.5},
      {"pk4", "counts", 2.0},
      {"vr_x", "rad", 1.0 * kRadPerDeg},
      {"vr_y", "rad", 1.0 * kRadPerDeg},
      {"vr_z", "rad", 1.0 * kRadPerDeg},
      {"delta_deg", "deg", 0.1},
      {"trans_mm", "mm", 0.3}};
  return features;
}

FeatureSpread feature_spread(const std::string& feature,
                             const std::vector<double>& values,
                             double zero_resolution) {
  FeatureSpread out;
  out.feature = feature;
  const Summary s = summarize(values);
  out.n = s.n;
  out.mean = s.mean;
  if (!s.sd) return out;
  out.sd = s.sd;
  const double half = student_t_quantile(0.975, static_cast<double>(s.n - 1)) *
                      *s.sd / std::sqrt(static_cast<double>(s.n));
  out.ci_low = *s.mean - half;
  out.ci_high = *s.mean + half;
  if (std::fabs(*s.mean) >= zero_resolution)
    out.cv = *s.sd / std::fabs(*s.mean);
  return out;
}

std::vector<CommandRepeatability> compute_repeatability(
    const PushTable& table) {
  std::vector<CommandRepeatability> commands;
  for (size_t r = 0; r < table.rows.size(); ++r) {
    const PushRow& row = table.rows[r];
    auto it = std::find_if(commands.begin(), commands.end(), [&](auto& c) {
      return c.theta_deg == row.theta_deg && c.alpha_deg == row.alpha_deg &&
             c.distance_mm == row.distance_mm;
    });
    if (it == commands.end()) {
      CommandRepeatability command;
      command.theta_deg = row.theta_deg;
      command.alpha_deg = row.alpha_deg;
      command.distance_mm = row.distance_mm;
      commands.push_back(std::move(command));
      it = commands.end() - 1;
    }
    ++it->pushes;
    it->rows.push_back(r);
  }
  const auto& features = repeatability_features();
  for (CommandRepeatability& c : commands) {
    for (size_t f = 0; f < features.size(); ++f) {
      std::vector<double> values;
      for (size_t r : c.rows) {
        if (const auto v = feature_value(table.rows[r], f))
          values.push_back(*v);
      }
      c.spread.push_back(feature_spread(features[f].name, values,
                                        features[f].zero_resolution));
    }
  }
  return commands;
}

std::string repeatability_verdict(const CommandRepeatability& command) {
  const std::string head =
      fmt::format("{}: {} push{}", command_text(command), command.pushes,
                  command.pushes == 1 ? "" : "es");
  if (command.pushes < 2)
    return head + " only: no sd, CV or interval (they need two repeats)";
  std::array<std::vector<std::string>, kCvBands.size() + 1> bands;
  std::vector<std::string> at_zero, too_few;
  const auto& features = repeatability_features();
  for (size_t f = 0; f < command.spread.size(); ++f) {
    const FeatureSpread& s = command.spread[f];
    if (!s.sd) {
      too_few.push_back(fmt::format("{} (n = {})", s.feature, s.n));
    } else if (!s.cv) {
      at_zero.push_back(
          fmt::format("{} (sd {:.3g} {})", s.feature, *s.sd, features[f].unit));
    } else {
      size_t band = 0;
      while (band < kCvBands.size() && *s.cv > kCvBands[band]) ++band;
      bands[band].push_back(fmt::format("{} ({})", s.feature, percent(*s.cv)));
    }
  }
  std::vector<std::string> parts;
  for (size_t b = 0; b < kCvBands.size(); ++b) {
    if (!bands[b].empty())
      parts.push_back(fmt::format("repeat within CV {:g} %: {}",
                                  100 * kCvBands[b],
                                  fmt::join(bands[b], ", ")));
  }
  if (!bands.back().empty())
    parts.push_back(fmt::format("do not repeat (CV > {:g} %): {}",
                                100 * kCvBands.back(),
                                fmt::join(bands.back(), ", ")));
  if (!at_zero.empty())
    parts.push_back(
        fmt::format("mean ~0, no CV: {}", fmt::join(at_zero, ", ")));
  if (!too_few.empty())
    parts.push_back(
        fmt::format("fewer than two values: {}", fmt::join(too_few, ", ")));
  return fmt::format("{}; {}", head, fmt::join(parts, "; "));
}

}  // namespace pushlab
