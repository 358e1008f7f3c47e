// A BioTac log read line by line: what is kept around the pushes, the
// statistics of every row, the 50 Hz grid and the figure's envelope, each
// against the same thing computed from every row in memory.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "io_test_session.h"
#include "pushlab/features/finger_tables.h"
#include "pushlab/features/pdc_envelope.h"
#include "pushlab/features/pdc_grid_sampler.h"
#include "pushlab/features/push_features.h"
#include "pushlab/features/push_series.h"
#include "pushlab/io/biotac_log.h"
#include "pushlab/io/csv_reader.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/session.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

using testing::test_dir;
using testing::write_text;

const std::vector<std::string> kShadowOrder{"ff", "mf", "rf", "lf", "th"};

// A native log at ~100 Hz with jitter from t = 0 to t_end, a 0.4 s gap at
// 31 s, PDC bumps at the pushes (every 20 s from 10 s) and electrodes.
struct GeneratedLog {
  std::vector<double> t;
  std::string text;
};

GeneratedLog generated_log(double t_end, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> jitter(-20, 20);
  std::uniform_int_distribution<int> noise(-3, 3);
  GeneratedLog g;
  std::ostringstream s;
  s << "t,th_pdc,ff_pdc,rf_pdc,ff_e1,ff_e2\n";
  long ticks = 0;  // 1e-4 s
  while (ticks * 1e-4 <= t_end) {
    const double t = static_cast<double>(ticks) / 1e4;
    const double local = std::fmod(t + 10.0, 20.0);
    const int bump = local > 0 && local < 7 ? static_cast<int>(40 * local) : 0;
    s << t << "," << 2000 + noise(rng) << "," << 1800 + bump + noise(rng) << ","
      << 1900 - bump / 2 + noise(rng) << "," << 3000 + noise(rng) << "," << 3100
      << "\n";
    g.t.push_back(t);
    ticks += 100 + jitter(rng);
    if (t < 31 && ticks * 1e-4 >= 31) ticks += 4000;
  }
  g.text = s.str();
  return g;
}

BiotacLog read_log(const std::string& path, const BiotacReadOptions& o = {}) {
  return read_biotac_log(path, kShadowOrder, "ff", o);
}

TEST(BiotacStream, TimelineMatchesEveryIntervalSorted) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> step(0.005, 0.02);
  for (int n : {2, 3, 4, 101, 1000, 1001}) {
    std::vector<double> t{0};
    for (int i = 1; i < n; ++i) {
      t.push_back(t.back() + (i == n / 2 ? 0.35 : step(rng)));
    }
    // Ground truth: the median of the sorted intervals.
    std::vector<double> dt;
    for (size_t i = 1; i < t.size(); ++i) dt.push_back(t[i] - t[i - 1]);
    std::sort(dt.begin(), dt.end());
    const size_t m = dt.size() / 2;
    const double median = dt.size() % 2 ? dt[m] : 0.5 * (dt[m - 1] + dt[m]);
    const BiotacTimeline timeline = BiotacTimeline::of(t);
    EXPECT_EQ(timeline.rows(), n);
    EXPECT_EQ(timeline.first(), t.front());
    EXPECT_EQ(timeline.last(), t.back());
    EXPECT_EQ(timeline.median_interval(), median) << n;
    const auto gaps = timeline.gaps();
    if (n >= 4) {
      ASSERT_EQ(gaps.size(), 1u) << n;
      EXPECT_EQ(gaps[0].t_from, t[n / 2 - 1]);
      EXPECT_EQ(gaps[0].t_to, t[n / 2]);
    }
  }
}

TEST(BiotacStream, TimelineFindsTheRateChangeOfEachBlock) {
  // 200 intervals of 10 ms, then 200 of 25 ms: the change lies in the block
  // that starts at row 200, whose first time is 2.0 s.
  std::vector<double> t;
  for (int i = 0; i <= 200; ++i) t.push_back(i * 0.01);
  for (int i = 1; i <= 200; ++i) t.push_back(2.0 + i * 0.025);
  const auto changes = BiotacTimeline::of(t).interval_changes("log.csv");
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0],
            "log.csv: the sample interval changes from 0.0100 s to 0.0250 s "
            "near t = 2.000 s (BioTac clock): instants are interpolated at "
            "either rate");
}

TEST(BiotacStream, KeepsTheRowsAroundThePushesAndTheirNeighbours) {
  const auto dir = test_dir("biotac-stream-keep");
  const GeneratedLog g = generated_log(80, 1);
  write_text(dir / "biotac.csv", g.text);
  const std::string path = (dir / "biotac.csv").string();
  BiotacReadOptions o;
  o.clock_offset_s = 2.5;
  o.keep = std::vector<std::pair<double, double>>{
      {20.0, 25.0}, {12.0, 14.0}, {24.0, 33.0}};
  const BiotacLog kept = read_log(path, o);
  // By hand: session times in [12, 14] or [20, 33], and one row either side.
  std::vector<double> want;
  for (size_t i = 0; i < g.t.size(); ++i) {
    const auto in = [&](size_t j) {
      const double ts = g.t[j] + 2.5;
      return (ts >= 12 && ts <= 14) || (ts >= 20 && ts <= 33);
    };
    if (in(i) || (i > 0 && in(i - 1)) || (i + 1 < g.t.size() && in(i + 1))) {
      want.push_back(g.t[i]);
    }
  }
  EXPECT_EQ(kept.t, want);
  EXPECT_EQ(kept.pdc.at("ff").size(), want.size());
  EXPECT_TRUE(kept.extra.empty());
  EXPECT_EQ(kept.extra_channels, 2);
  // The statistics still cover every row.
  const BiotacLog all = read_log(path);
  EXPECT_EQ(all.t, g.t);
  EXPECT_EQ(all.extra.at("ff_e2").size(), g.t.size());
  EXPECT_EQ(kept.rows(), static_cast<long long>(g.t.size()));
  EXPECT_EQ(kept.median_interval(), all.median_interval());
  ASSERT_EQ(kept.gaps().size(), 1u);
  EXPECT_EQ(kept.gaps()[0].t_from, all.gaps()[0].t_from);
}

TEST(BiotacStream, FeaturesFromTheKeptRowsEqualThoseFromEveryRow) {
  const auto dir = test_dir("biotac-stream-features");
  write_text(dir / "biotac.csv", generated_log(95, 2).text);
  SessionManifest m;
  m.name = "stream";
  m.push_finger = "ff";
  m.spring_finger = "rf";
  m.biotac.clock_offset_s = 0.5;
  PushLog pushes;
  for (int k = 0; k < 4; ++k) {
    PushCommand p;
    p.push_id = k;
    p.t_start = 10.5 + 20 * k + (k == 1 ? 1.2 : 0);  // push 1 in the gap
    pushes.pushes.push_back(p);
  }
  BiotacReadOptions o;
  o.clock_offset_s = 0.5;
  const BiotacLog all = read_log((dir / "biotac.csv").string(), o);
  SeriesOptions series;
  o.keep =
      push_spans(pushes, m.timing, {series.lead_s + 0.2, series.tail_s + 0.2});
  const BiotacLog kept = read_log((dir / "biotac.csv").string(), o);
  ASSERT_LT(kept.t.size(), all.t.size() / 2);

  const SessionFeatures a = compute_session_features(m, all, pushes, Track{});
  const SessionFeatures b = compute_session_features(m, kept, pushes, Track{});
  ASSERT_EQ(a.pushes.size(), b.pushes.size());
  int with_pk = 0;
  for (size_t i = 0; i < a.pushes.size(); ++i) {
    const PushFeatures& x = a.pushes[i];
    const PushFeatures& y = b.pushes[i];
    EXPECT_EQ(x.haptic.baseline, y.haptic.baseline) << i;
    EXPECT_EQ(x.haptic.p, y.haptic.p) << i;
    EXPECT_EQ(x.haptic.pk4, y.haptic.pk4) << i;
    EXPECT_EQ(x.reason, y.reason) << i;
    with_pk += x.haptic.pk4.has_value();
    ASSERT_EQ(x.fingers.size(), y.fingers.size());
    for (size_t f = 0; f < x.fingers.size(); ++f) {
      EXPECT_EQ(x.fingers[f].pdc, y.fingers[f].pdc);
      EXPECT_EQ(x.fingers[f].pdc_peak, y.fingers[f].pdc_peak);
      EXPECT_EQ(x.fingers[f].t_peak, y.fingers[f].t_peak);
    }
  }
  EXPECT_EQ(with_pk, 3);  // push 1's window holds the 0.4 s gap
  series.signals = false;
  EXPECT_EQ(
      series_table_csv(compute_session_series(m, all, Track{}, a, series)),
      series_table_csv(compute_session_series(m, kept, Track{}, b, series)));
}

// The grid sampler, fed row by row, against pdc_at over every row at once.
TEST(BiotacStream, GridSamplerEqualsTheInstantRuleOverEveryRow) {
  const auto dir = test_dir("biotac-stream-grid");
  write_text(dir / "biotac.csv", generated_log(60, 3).text);
  BiotacReadOptions o;
  o.clock_offset_s = -0.013;
  const BiotacLog all = read_log((dir / "biotac.csv").string(), o);
  const HapticOptions haptic;
  // Instants from before the log to after it.
  const long k_first = -20, k_last = 3020;
  std::vector<long> ks;
  std::vector<std::vector<std::optional<double>>> got;
  PdcGridSampler sampler(k_first, k_last, 50.0, haptic,
                         [&](long k, const auto& pdc) {
                           ks.push_back(k);
                           got.push_back(pdc);
                         });
  o.keep.emplace();  // none kept: the sampler alone sees the rows
  o.sinks = {&sampler};
  const BiotacLog none = read_log((dir / "biotac.csv").string(), o);
  EXPECT_TRUE(none.t.empty());
  ASSERT_EQ(sampler.fingers(), (std::vector<std::string>{"th", "ff", "rf"}));
  ASSERT_EQ(ks.size(), static_cast<size_t>(k_last - k_first + 1));
  long present = 0, missing_inside = 0;
  for (size_t f = 0; f < 3; ++f) {
    const PdcSignal whole =
        pdc_signal(all, sampler.fingers()[f], o.clock_offset_s);
    for (size_t i = 0; i < ks.size(); ++i) {
      EXPECT_EQ(ks[i], k_first + static_cast<long>(i));
      const double t = static_cast<double>(ks[i]) / 50.0;
      const std::optional<double> want = pdc_at(whole, t, haptic);
      ASSERT_EQ(got[i][f], want) << "t = " << t;
      present += want.has_value();
      missing_inside += !want && t > 1 && t < 59;
    }
  }
  EXPECT_GT(present, 3 * 2900);
  EXPECT_GT(missing_inside, 0);  // the gap at 31 s
}

TEST(BiotacStream, EnvelopeKeepsEverySampleOfAShortLogAndTheExtremesOfALong) {
  PdcEnvelope small;
  small.begin({"ff"});
  for (int i = 0; i < 1000; ++i)
    small.row(i * 0.01, {static_cast<double>(i % 7)});
  EXPECT_FALSE(small.decimated());
  EXPECT_EQ(small.points("ff").t.size(), 1000u);
  EXPECT_EQ(small.points("ff").pdc[13], 13 % 7);
  EXPECT_TRUE(small.points("th").t.empty());

  // 10^6 samples with one spike up and one down: the envelope is bounded,
  // in time order, and keeps both spikes and every bin's extremes.
  PdcEnvelope big;
  big.begin({"ff", "th"});
  const long n = 1000000;
  for (long i = 0; i < n; ++i) {
    double v = std::sin(i * 1e-4) * 100;
    if (i == 123457) v = 1000;
    if (i == 876543) v = -1000;
    big.row(i * 0.001, {v, -v});
  }
  ASSERT_TRUE(big.decimated());
  const PdcSignal ff = big.points("ff");
  EXPECT_LE(ff.t.size(), PdcEnvelope::kMaxPoints);
  EXPECT_GT(ff.t.size(), PdcEnvelope::kMaxPoints / 4);
  EXPECT_TRUE(std::is_sorted(ff.t.begin(), ff.t.end()));
  EXPECT_EQ(*std::max_element(ff.pdc.begin(), ff.pdc.end()), 1000);
  EXPECT_EQ(*std::min_element(ff.pdc.begin(), ff.pdc.end()), -1000);
  const PdcSignal th = big.points("th");
  EXPECT_EQ(*std::max_element(th.pdc.begin(), th.pdc.end()), 1000);
  // With a range, only its rows and the one either side of it.
  PdcEnvelope ranged(std::make_pair(2.0, 3.0));
  ranged.begin({"ff"});
  for (int i = 0; i < 500; ++i) ranged.row(i * 0.01 + 0.005, {1.0 * i});
  const PdcSignal r = ranged.points("ff");
  ASSERT_EQ(r.t.size(), 102u);
  EXPECT_EQ(r.pdc.front(), 199);  // t = 1.995 s
  EXPECT_EQ(r.pdc.back(), 300);   // t = 3.005 s
  // The spike's time is its own.
  const auto at =
      std::max_element(ff.pdc.begin(), ff.pdc.end()) - ff.pdc.begin();
  EXPECT_DOUBLE_EQ(ff.t[at], 123457 * 0.001);
}

// Records cut by the 1 MB read: quoted cells with newlines and CRLF line ends
// split wherever the chunks end, as parse_csv of the whole text has them.
TEST(BiotacStream, CsvRecordsSplitAcrossReadsAsInOnePiece) {
  std::ostringstream s;
  s << "a,b,c\r\n";
  std::vector<std::vector<std::string>> want;
  for (int i = 0; i < 100000; ++i) {
    const std::string quoted = "x\"\"y\n" + std::to_string(i);
    s << i << ",\"" << quoted << "\"," << std::string(i % 13, 'z') << "\r\n";
    if (i % 1000 == 7) s << "# a comment\n\n";
    want.push_back({std::to_string(i), "x\"y\n" + std::to_string(i),
                    std::string(i % 13, 'z')});
  }
  std::istringstream in(s.str());
  CsvRecordStream records(in, "big.csv");
  std::vector<std::string> cells;
  long line = 0;
  ASSERT_TRUE(records.next(cells, line));
  EXPECT_EQ(cells, (std::vector<std::string>{"a", "b", "c"}));
  long expected_line = 2;
  for (size_t i = 0; i < want.size(); ++i) {
    ASSERT_TRUE(records.next(cells, line)) << i;
    ASSERT_EQ(cells, want[i]) << i;
    ASSERT_EQ(line, expected_line) << i;
    expected_line += 2 + (i % 1000 == 7 ? 2 : 0);
  }
  EXPECT_FALSE(records.next(cells, line));
  ASSERT_GT(s.str().size(), 2u << 20);  // more than two reads
}

// A damaged log read around the pushes says what the whole file says.
TEST(BiotacStream, ProblemsAreWordedAsWhenReadWhole) {
  const auto dir = test_dir("biotac-stream-errors");
  std::string text = "t,ff_pdc\n";
  for (int i = 0; i < 300; ++i) text += fmt::format("{},{}\n", i * 0.01, i);
  for (int i = 100; i < 120; ++i) text += fmt::format("{},{}\n", i * 0.01, i);
  text += "3.5,abc\n";
  write_text(dir / "biotac.csv", text);
  const std::string path = (dir / "biotac.csv").string();
  BiotacReadOptions o;
  o.keep = std::vector<std::pair<double, double>>{{0.5, 0.7}};
  std::string whole, streamed;
  try {
    read_log(path);
  } catch (const InputError& e) {
    whole = e.what();
  }
  try {
    read_log(path, o);
  } catch (const InputError& e) {
    streamed = e.what();
  }
  EXPECT_EQ(streamed, whole);
  EXPECT_NE(whole.find("column 'ff_pdc': expected a finite number, got 'abc'"),
            std::string::npos)
      << whole;
  EXPECT_NE(whole.find("lines 302-321 repeat the times of lines 102-121"),
            std::string::npos)
      << whole;
  EXPECT_LT(whole.find("'abc'"), whole.find("repeat the times"));
}

// A log too long to read again whole (over 32 MB) names the first line
// whose time does not increase, from the one pass, instead of "not a valid
// log" or ~10 times its size in memory.
TEST(BiotacStream, LongLogNamesItsFirstProblemFromTheOnePass) {
  const auto dir = test_dir("biotac-stream-long-error");
  const std::string path = (dir / "biotac.csv").string();
  {
    std::ofstream out(path, std::ios::binary);
    out << "t,ff_pdc\n";
    // 2.6 M rows of ~13.5 bytes: 35 MB; line k + 2 holds row k.
    for (long k = 0; k < 2600000; ++k) {
      const long ms = k == 2000000 ? 1999998 : k;  // goes back at row 2e6
      out << ms / 1000 << '.' << fmt::format("{:03d}", ms % 1000) << ",2000\n";
    }
  }
  ASSERT_GT(fs::file_size(path), 32u << 20);
  BiotacReadOptions o;
  o.keep = std::vector<std::pair<double, double>>{{5, 6}};
  try {
    read_log(path, o);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              path +
                  ":2000002: time 1999.998 s goes back before the "
                  "previous sample's 1999.999 s (line 2000001); expected "
                  "strictly increasing times (the first such line; a log "
                  "this long is not read again whole to list every "
                  "problem)");
  }
  fs::remove(path);
}

}  // namespace
}  // namespace pushlab
