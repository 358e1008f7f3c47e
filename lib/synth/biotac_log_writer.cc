#include "pushlab/synth/biotac_log_writer.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "pushlab/io/csv_writer.h"

namespace pushlab {
namespace {

// rostopic echo -p of sr_robot_msgs/BiotacAll, the oldest layout
// (pac0, pac1, pdc, tac, tdc, electrodes[19]), tactiles in ff mf rf lf th.
std::string ros_biotac_csv(
    const SynthOptions& options, double start_s,
    const std::vector<double>& biotac_t,
    const std::map<std::string, std::vector<double>>& clean,
    const std::vector<std::string>& fingers,
    std::normal_distribution<double>& pdc_noise, std::mt19937_64& rng) {
  std::vector<std::string> header{"%time", "field.header.seq",
                                  "field.header.stamp",
                                  "field.header.frame_id"};
  for (int t = 0; t < 5; ++t) {
    for (const char* s : {"pac0", "pac1", "pdc", "tac", "tdc"}) {
      header.push_back(fmt::format("field.tactiles{}.{}", t, s));
    }
    for (int e = 0; e < 19; ++e) {
      header.push_back(fmt::format("field.tactiles{}.electrodes{}", t, e));
    }
  }
  CsvWriter w(header);
  for (size_t j = 0; j < biotac_t.size(); ++j) {
    const auto ns = static_cast<long long>(std::llround(
        (biotac_t[j] - options.clock_offset_s + start_s + 1.7e9) * 1e9));
    w.cell(ns).cell(static_cast<long long>(j)).cell(ns).cell("rh_palm");
    for (const auto& f : fingers) {
      const BiotacReading b =
          generated_biotac(static_cast<std::int16_t>(
                               std::lround(clean.at(f)[j] + pdc_noise(rng))),
                           BiotacLayout::kCurrent);
      w.cell(static_cast<long long>(b.pac0))
          .cell(static_cast<long long>(b.pac1))
          .cell(static_cast<long long>(b.pdc))
          .cell(static_cast<long long>(b.tac))
          .cell(static_cast<long long>(b.tdc));
      for (std::int16_t e : b.electrodes) w.cell(static_cast<long long>(e));
    }
    w.end_row();
  }
  return w.text();
}

// The PDC a native log holds, per finger of finger_names(): an integer count
// with sensor noise; a noise-free log stays unquantised so that tests can
// recompute truth/ from the session's own files.
std::map<std::string, std::vector<double>> logged_pdc(
    const SynthOptions& options,
    const std::map<std::string, std::vector<double>>& clean, size_t samples,
    std::normal_distribution<double>& pdc_noise, std::mt19937_64& rng) {
  std::map<std::string, std::vector<double>> logged;
  for (size_t j = 0; j < samples; ++j) {
    for (const auto& f : finger_names()) {
      const double v = clean.at(f)[j];
      logged[f].push_back(options.noise > 0 ? static_cast<double>(std::lround(
                                                  v + pdc_noise(rng)))
                                            : v);
    }
  }
  return logged;
}

std::string native_biotac_csv(
    const SynthOptions& options, double start_s,
    const std::vector<double>& biotac_t,
    const std::map<std::string, std::vector<double>>& logged) {
  std::vector<std::string> header{"t"};
  for (const auto& f : finger_names()) header.push_back(f + "_pdc");
  CsvWriter w(header);
  for (size_t j = 0; j < biotac_t.size(); ++j) {
    w.cell(biotac_t[j] - options.clock_offset_s + start_s);
    for (const auto& f : finger_names()) {
      const double v = logged.at(f)[j];
      if (options.noise > 0) {
        w.cell(static_cast<long long>(v));
      } else {
        w.cell(v);
      }
    }
    w.end_row();
  }
  return w.text();
}

// A message holds whole counts: a noise-free log is rounded there.
std::int16_t pdc_count(double value) {
  const double limit = std::numeric_limits<std::int16_t>::max();
  return static_cast<std::int16_t>(
      std::lround(std::clamp(value, -limit - 1, limit)));
}

void add_tactiles(const SynthOptions& options,
                  const std::vector<double>& biotac_t,
                  const std::map<std::string, std::vector<double>>& logged,
                  const std::vector<std::string>& fingers,
                  SessionBagWriter& bag) {
  const BiotacLayout layout = bag.biotac_layout();
  for (size_t j = 0; j < biotac_t.size(); ++j) {
    std::array<BiotacReading, 5> tactiles;
    for (size_t k = 0; k < tactiles.size(); ++k) {
      tactiles[k] =
          generated_biotac(pdc_count(logged.at(fingers[k])[j]), layout);
    }
    bag.add_tactile(biotac_t[j] - options.clock_offset_s, tactiles);
  }
}

}  // namespace

void write_biotac_log(const SynthOptions& options, double start_s,
                      const std::vector<double>& biotac_t,
                      const std::map<std::string, std::vector<double>>& clean,
                      SessionManifest& manifest, OutputDir& out,
                      SessionBagWriter* bag, std::mt19937_64& rng) {
  std::normal_distribution<double> pdc_noise(0.0, 0.6 * options.noise);
  if (options.biotac_form == "ros") {
    out.write_text("biotac.csv",
                   ros_biotac_csv(options, start_s, biotac_t, clean,
                                  manifest.biotac.fingers, pdc_noise, rng));
    manifest.biotac.clock_offset_s = options.clock_offset_s - 1.7e9;
    return;
  }
  // The bag's PDC are the native log's, drawn in the same order.
  const auto logged =
      logged_pdc(options, clean, biotac_t.size(), pdc_noise, rng);
  if (bag) {
    add_tactiles(options, biotac_t, logged, manifest.biotac.fingers, *bag);
  } else {
    out.write_text("biotac.csv",
                   native_biotac_csv(options, start_s, biotac_t, logged));
  }
}

}  // namespace pushlab
