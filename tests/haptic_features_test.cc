// lib/haptic: the PDC value at an instant, the baseline and pk1..pk4
// (docs/methods.md section 1, "Haptic signal" and "pk features"), by hand.
#include "pushlab/haptic/haptic_features.h"

#include <gtest/gtest.h>

#include "pushlab/io/biotac_log.h"
#include "pushlab/io/input_error.h"

namespace pushlab {
namespace {

PdcSignal signal(std::vector<double> t, std::vector<double> y) {
  return PdcSignal{std::move(t), std::move(y)};
}

TEST(PdcAt, AveragesTheSamplesWithin25ms) {
  // 10, 20, 30 lie within +-25 ms of 1.0; 100 at 0.97 and 1.03 do not.
  const PdcSignal s =
      signal({0.97, 0.98, 1.0, 1.02, 1.03}, {100, 10, 20, 30, 100});
  ASSERT_TRUE(pdc_at(s, 1.0));
  EXPECT_DOUBLE_EQ(*pdc_at(s, 1.0), 20.0);
}

TEST(PdcAt, InterpolatesWhenNoSampleIsClose) {
  // Neighbours 60 ms apart, instant 15 ms after the first: no sample within
  // 25 ms of 1.045? 1.0 is 45 ms away, 1.06 is 15 ms away -> that one only.
  const PdcSignal s = signal({1.0, 1.06}, {10, 40});
  EXPECT_DOUBLE_EQ(*pdc_at(s, 1.045), 40.0);
  // 1.03: both 30 ms away, none within 25 ms: 10 + 0.5 * 30.
  EXPECT_DOUBLE_EQ(*pdc_at(s, 1.03), 25.0);
  const PdcSignal w = signal({0.0, 0.09}, {0, 90});
  // 0.03 s: no sample within 25 ms (0.0 is 30 ms, 0.09 is 60 ms away).
  EXPECT_DOUBLE_EQ(*pdc_at(w, 0.03), 30.0);
}

TEST(PdcAt, GapOver100msMakesTheValueMissing) {
  const PdcSignal s = signal({0.0, 0.01, 0.2, 0.21}, {1, 1, 5, 5});
  EXPECT_FALSE(pdc_at(s, 0.1));
  // A sample 10 ms away does not help when the instant lies inside the gap.
  EXPECT_FALSE(pdc_at(s, 0.02));
  EXPECT_TRUE(pdc_at(s, 0.01));    // on a sample
  EXPECT_FALSE(pdc_at(s, -0.01));  // before the log
  EXPECT_FALSE(pdc_at(s, 0.3));    // after the log
  // Exactly 100 ms between neighbours is still no gap.
  const PdcSignal e = signal({0.0, 0.1}, {0, 10});
  EXPECT_NEAR(*pdc_at(e, 0.05), 5.0, 1e-12);
}

TEST(PdcBaseline, MeanOverTheWindowIncludingItsEnds) {
  const PdcSignal s =
      signal({-0.4, -0.3, -0.2, -0.1, 0.0, 0.1}, {100, 1, 2, 3, 4, 100});
  EXPECT_DOUBLE_EQ(*pdc_baseline(s, -0.3, 0.0), 2.5);
  // A window the log does not cover, or covers with a gap, has no baseline.
  EXPECT_FALSE(pdc_baseline(s, 0.5, 0.8));
  const PdcSignal g = signal({-0.3, -0.15, 0.0}, {1, 2, 3});
  EXPECT_FALSE(pdc_baseline(g, -0.3, 0.0));
  const PdcSignal late = signal({-0.15, -0.1, 0.0}, {1, 2, 3});
  EXPECT_FALSE(pdc_baseline(late, -0.3, 0.0));  // starts 150 ms late
}

// A signal sampled every 10 ms: baseline 50, then y(t) known in closed form.
PdcSignal ramp(double (*y)(double), double from, double to) {
  PdcSignal s;
  for (int i = 0; from + i * 0.01 <= to + 1e-9; ++i) {
    const double t = from + i * 0.01;
    s.t.push_back(t);
    s.pdc.push_back(y(t));
  }
  return s;
}

TEST(HapticFeatures, PkFromAPiecewiseLinearSignal) {
  // p(t) = 0 before 0; rises 20 counts/s to 1.7 (34); falls 10 counts/s to
  // 3.5 (16); falls 4 counts/s to 7.0 (2). Baseline 1000.
  auto y = [](double t) {
    if (t <= 0) return 1000.0;
    if (t <= 1.7) return 1000 + 20 * t;
    if (t <= 3.5) return 1034 - 10 * (t - 1.7);
    return 1016 - 4 * (t - 3.5);
  };
  const PdcSignal s = ramp(y, -1.0, 8.0);
  const SessionManifest::Timing timing;  // the defaults
  const HapticFeatures f = compute_haptic_features(s, 0.0, timing);
  ASSERT_TRUE(f.haptic_ok);
  EXPECT_NEAR(*f.baseline, 1000.0, 1e-9);
  // Averaging +-25 ms (5 samples, symmetric) keeps a linear signal exact;
  // at the kinks it averages the two slopes: p(0) = mean of {0,0,0,0.2,0.4}.
  EXPECT_NEAR(*f.p[0], 0.12, 1e-9);
  // At 1.7: samples 1.68..1.72 -> 33.6, 33.8, 34, 33.9, 33.8.
  EXPECT_NEAR(*f.p[1], (33.6 + 33.8 + 34 + 33.9 + 33.8) / 5, 1e-9);
  EXPECT_NEAR(*f.pk1, (*f.p[1] - *f.p[0]) / 1.7, 1e-12);
  EXPECT_NEAR(*f.pk2, (*f.p[2] - *f.p[1]) / 1.8, 1e-12);
  EXPECT_NEAR(*f.pk3, (*f.p[3] - *f.p[2]) / 3.5, 1e-12);
  EXPECT_NEAR(*f.pk4, 2.0, 1e-9);
  EXPECT_NEAR(*f.pk1, 33.7 / 1.7, 1e-9);  // (33.82 - 0.12) / 1.7
}

TEST(HapticFeatures, ClockOffsetShiftsTheBiotacTimes) {
  BiotacLog log;
  log.file = "biotac.csv";
  for (int i = 0; i <= 1000; ++i) {
    log.t.push_back(100.0 + i * 0.01);  // BioTac clock 100..110 s
    log.pdc["ff"].push_back(i < 500 ? 0.0 : 10.0 * (i - 500) * 0.01);
  }
  // Session t = biotac t - 100: the step at biotac 105 s is at session 5 s.
  const PdcSignal s = pdc_signal(log, "ff", -100.0);
  EXPECT_DOUBLE_EQ(s.t.front(), 0.0);
  SessionManifest::Timing timing;
  timing.samples_s = {0.0, 1.0, 2.0, 3.0};
  timing.baseline_s = {-0.3, 0.0};
  const HapticFeatures f = compute_haptic_features(s, 5.0, timing);
  ASSERT_TRUE(f.haptic_ok);
  EXPECT_NEAR(*f.pk2, 10.0, 1e-9);
  EXPECT_NEAR(*f.pk3, 10.0, 1e-9);
  EXPECT_NEAR(*f.pk4, 30.0 - *f.baseline, 1e-9);
  EXPECT_THROW(pdc_signal(log, "th", 0.0), InputError);
}

TEST(HapticFeatures, GapAtOneInstantMakesThatPushMissing) {
  PdcSignal s = ramp([](double t) { return 5.0 * t; }, -1.0, 8.0);
  // Remove 3.4 .. 3.6 s: the instant 3.5 lies inside a 210 ms gap.
  PdcSignal cut;
  for (size_t i = 0; i < s.t.size(); ++i) {
    if (s.t[i] > 3.395 && s.t[i] < 3.605) continue;
    cut.t.push_back(s.t[i]);
    cut.pdc.push_back(s.pdc[i]);
  }
  const HapticFeatures f =
      compute_haptic_features(cut, 0.0, SessionManifest::Timing{});
  EXPECT_FALSE(f.haptic_ok);
  EXPECT_FALSE(f.p[2]);
  // 0, 1.7 and 7.0 are fine, yet the push's features go missing together.
  ASSERT_TRUE(f.p[0] && f.p[1] && f.p[3]);
  EXPECT_NEAR(*f.p[1] - *f.p[0], 5.0 * 1.7, 1e-9);
  EXPECT_FALSE(f.pk1);
  EXPECT_FALSE(f.pk2);
  EXPECT_FALSE(f.pk3);
  EXPECT_FALSE(f.pk4);
}

}  // namespace
}  // namespace pushlab
