// Every finger through generated sessions: synth names the spring finger and
// the group in session.yaml, extract's spring_pdc and fingers.csv follow the
// generator's truth/pushes.csv and its force balance (lib/synth/timeline.cc:
// the fixed thumb carries push + spring), and `fit --law stiffness` on the
// extracted table recovers the law PDC = 6.76 x - 7 the generator draws
// spring_pdc from (lib/synth/motion_model.cc).
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "pushlab/features/push_features.h"
#include "pushlab/io/csv_reader.h"
#include "pushlab/io/session.h"
#include "pushlab/io/session_manifest.h"
#include "test_support.h"
#include "truth_track.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

using test::q;

// P_d = (-30, 15), P_l 4..10 mm three times each (21 pushes): seven
// distances spread spring_disp_mm over ~2.3..4.9 mm. The thesis's noise.
const char* kHybridDistance =
    "hybrid-distance --duration-scale 0.25 --fps 10 --seed 5 "
    "--resolution 320x240";

fs::path extracted_hybrid_distance() {
  const fs::path session =
      test::generated_session("fingers-hybrid-distance", kHybridDistance);
  return test::shared_dir("shared", "fingers-hybrid-distance-out",
                          kHybridDistance, [&session](const fs::path& out) {
                            const test::RunResult r = test::run(
                                test::pushlab() + " extract " + q(session) +
                                " -o " + q(out / "x") + " -q -j 2");
                            if (r.exit_code != 0)
                              throw std::runtime_error(r.output);
                          });
}

fs::path hybrid_distance_session() {
  return test::generated_session("fingers-hybrid-distance", kHybridDistance);
}

// fingers.csv as (push_id, finger) -> column -> cell.
std::map<std::pair<long long, std::string>, std::map<std::string, std::string>>
finger_rows(const fs::path& file) {
  const CsvTable t = read_csv(file.string());
  std::map<std::pair<long long, std::string>,
           std::map<std::string, std::string>>
      rows;
  for (size_t i = 0; i < t.rows.size(); ++i) {
    auto& row = rows[{t.integer(i, t.require_column("push_id")),
                      t.rows[i][t.require_column("finger")]}];
    for (size_t c = 0; c < t.header.size(); ++c)
      row[t.header[c]] = t.rows[i][c];
  }
  return rows;
}

TEST(FingerSessions, SynthNamesTheSpringFingerAndTheGroup) {
  const std::string tiny =
      " --pushes 1 --duration-scale 0.1 --fps 5 --resolution 160x120";
  struct Case {
    std::string name, args;
    std::optional<std::string> spring, group;
  } cases[] = {
      {"fingers-synth-enhanced", "enhanced" + tiny, "rf", "generated-yaw"},
      {"fingers-synth-vf",
       "virtual-frame --manipulation pitch --group box-a" + tiny, std::nullopt,
       "box-a"},
      {"fingers-synth-md", "multi-distance --manipulation pitch" + tiny,
       std::nullopt, std::nullopt},
      {"fingers-synth-hd", "hybrid-direction" + tiny, "rf", std::nullopt},
  };
  for (const Case& c : cases) {
    const fs::path dir = test::generated_session(c.name, c.args);
    const SessionManifest m = read_session_manifest(dir.string());
    EXPECT_EQ(m.spring_finger, c.spring) << c.args;
    EXPECT_EQ(m.group, c.group) << c.args;
    // The session opens: the log has the spring finger's PDC.
    SessionOpenOptions open;
    open.scan_video = false;
    EXPECT_NO_THROW(open_session(dir.string(), open)) << c.args;
  }
  const test::RunResult r =
      test::run(test::pushlab() + " synth enhanced --group '' -o " +
                q(test::fresh_dir("fingers-bad-group")));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--group: expected a non-empty name"),
            std::string::npos)
      << r.output;
}

TEST(FingerSessions, SpringPdcFollowsTruthAndFingersCsv) {
  const fs::path session = hybrid_distance_session();
  const fs::path out = extracted_hybrid_distance() / "x";
  const CsvTable pushes = read_csv((out / "pushes.csv").string());
  const CsvTable truth = read_csv((session / "truth/pushes.csv").string());
  const auto fingers = finger_rows(out / "fingers.csv");
  ASSERT_EQ(pushes.rows.size(), 21u);
  ASSERT_EQ(truth.rows.size(), 21u);
  // spring_pdc right after the last of push_table_columns().
  const int last = pushes.require_column("trans_sd_mm");
  EXPECT_EQ(pushes.header.at(last + 1), "spring_pdc");
  ASSERT_EQ(fingers.size(), 21u * 5);
  // The error of a peak: PDC noise sd 0.6 plus integer rounding (sd 0.29) is
  // 0.67 per sample, 0.3 on a +-25 ms mean of ~5 samples, 0.12 on the
  // baseline. The spring's flat top (minimum jerk) holds ~12 independent
  // means within 0.1 count of the peak; their maximum lies ~1.6 sd (0.5)
  // above it. Drift adds < 0.25. So |error| < 1.5, and its mean is > 0.
  double sum = 0;
  for (size_t i = 0; i < pushes.rows.size(); ++i) {
    const long long id = pushes.integer(i, pushes.require_column("push_id"));
    const double spring = pushes.number(i, pushes.require_column("spring_pdc"));
    const double expected = truth.number(i, truth.require_column("spring_pdc"));
    EXPECT_NEAR(spring, expected, 1.5) << "push " << id;
    sum += spring - expected;
    const auto& rf = fingers.at({id, "rf"});
    EXPECT_EQ(rf.at("role"), "spring");
    EXPECT_EQ(rf.at("pdc_peak"),
              pushes.rows[i][pushes.require_column("spring_pdc")]);
    // The spring peaks at the end of the forward push, 3 s x 0.25.
    EXPECT_NEAR(std::stod(rf.at("t_peak")), 0.75, 0.2) << "push " << id;
    EXPECT_EQ(fingers.at({id, "ff"}).at("role"), "push");
    EXPECT_EQ(fingers.at({id, "th"}).at("role"), "other");
  }
  const double mean = sum / 21;
  EXPECT_GT(mean, 0.0);
  EXPECT_LT(mean, 1.0);
}

TEST(FingerSessions, FixedFingerCarriesPushAndSpring) {
  const auto fingers =
      finger_rows(extracted_hybrid_distance() / "x" / "fingers.csv");
  for (long long id = 0; id < 21; ++id) {
    const auto& th = fingers.at({id, "th"});
    const auto& ff = fingers.at({id, "ff"});
    const auto& rf = fingers.at({id, "rf"});
    auto v = [](const std::map<std::string, std::string>& row,
                const std::string& c) { return std::stod(row.at(c)); };
    // At an instant the three zeroed values (sd 0.32 each, no bias) add up:
    // sd 0.56 of the difference, 2 counts is 3.5 sd.
    for (const char* k : {"pdc_0", "pdc_1", "pdc_2", "pdc_3"}) {
      EXPECT_NEAR(v(th, k), v(ff, k) + v(rf, k), 2.0) << id << " " << k;
    }
    // Push and spring peak together at 3 s x 0.25 (both flat there); the
    // thumb's one maximum is biased like each of the other two (~0.5), so
    // the sum of theirs is ~0.5 higher, with sd ~0.5: within 2.5.
    EXPECT_NEAR(v(th, "pdc_peak"), v(ff, "pdc_peak") + v(rf, "pdc_peak"), 2.5)
        << id;
    // The grasp's untouched fingers stay at their baseline.
    EXPECT_LT(std::fabs(v(fingers.at({id, "mf"}), "pdc_peak")), 2.5) << id;
  }
}

// `pushlab fit --law LAW` of the extracted session into `out`: fits.csv's
// rows, all of LAW, by parameter.
struct LawFit {
  CsvTable fits;
  std::map<std::string, size_t> row;
  double value(const char* param, const char* column) const {
    return fits.number(row.at(param), fits.require_column(column));
  }
};
LawFit fit_extracted(const std::string& law, const fs::path& out) {
  const fs::path pushes = extracted_hybrid_distance() / "x" / "pushes.csv";
  const test::RunResult r = test::run(test::pushlab() + " fit " + q(pushes) +
                                      " --law " + law + " -q -o " + q(out));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  LawFit fit{read_csv((out / "fits.csv").string()), {}};
  for (size_t i = 0; i < fit.fits.rows.size(); ++i) {
    EXPECT_EQ(fit.fits.rows[i][fit.fits.require_column("law")], law);
    fit.row[fit.fits.rows[i][fit.fits.require_column("param")]] = i;
  }
  return fit;
}

TEST(FingerSessions, StiffnessLawFromTheExtractedTable) {
  const fs::path out = test::fresh_dir("fingers-stiffness");
  const LawFit fit = fit_extracted("stiffness", out);
  const auto value = [&](const char* param, const char* column) {
    return fit.value(param, column);
  };
  EXPECT_EQ(value("slope", "n"), 21);
  // The law the generator draws from: PDC = 6.76 x - 7.
  EXPECT_LT(value("slope", "ci_low"), 6.76);
  EXPECT_GT(value("slope", "ci_high"), 6.76);
  EXPECT_LT(value("intercept", "ci_low"), -7.0);
  EXPECT_GT(value("intercept", "ci_high"), -7.0);
  // And the interval is informative: narrower than +-25 % of the slope.
  EXPECT_LT(value("slope", "ci_high") - value("slope", "ci_low"), 0.5 * 6.76);
}

// Fig. 4.31 from the extracted session: the generator's fixed thumb carries
// push + spring (lib/synth/timeline.cc), a slope of 1 with no intercept.
TEST(FingerSessions, ForceBalanceFromTheExtractedTable) {
  const fs::path out = test::fresh_dir("fingers-force-balance");
  const LawFit fit = fit_extracted("force_balance", out);
  const auto value = [&](const char* param, const char* column) {
    return fit.value(param, column);
  };
  EXPECT_EQ(value("slope", "n"), 21);
  EXPECT_LT(value("slope", "ci_low"), 1.0);
  EXPECT_GT(value("slope", "ci_high"), 1.0);
  EXPECT_LT(value("slope", "ci_high") - value("slope", "ci_low"), 0.2);
  EXPECT_TRUE(fs::exists(out / "force_balance_th_pdc_peak.png"));
}

TEST(FingerSessions, SeriesAndSignalsCoverTheirGrids) {
  const fs::path session = hybrid_distance_session();
  const fs::path out = extracted_hybrid_distance() / "x";
  const CsvTable series = read_csv((out / "series.csv").string());
  EXPECT_EQ(series.header,
            (std::vector<std::string>{"push_id", "t_rel", "th_pdc", "ff_pdc",
                                      "mf_pdc", "rf_pdc", "lf_pdc", "yaw_deg",
                                      "pitch_deg", "roll_deg"}));
  // k from round(50 (-0.3 - 0.7)) = -50 to round(50 (7 x 0.25 + 2)) =
  // round(187.5) = 188: t_rel -1 .. 3.76 s, 239 rows per push.
  ASSERT_EQ(series.rows.size(), 21u * 239);
  EXPECT_EQ(series.rows[0][1], "-1");
  EXPECT_EQ(series.rows[238][1], "3.76");
  EXPECT_EQ(series.rows[239][0], "1");
  // At t_rel = s_0 = 0 (row 50 of each push) the series is fingers.csv's
  // pdc_0: the same instant rule and baseline. (The other s_k = 0.425,
  // 0.875, 1.75 s are off the 50 Hz grid.)
  const auto fingers = finger_rows(out / "fingers.csv");
  const int ff = series.require_column("ff_pdc");
  const int rf = series.require_column("rf_pdc");
  for (long long id = 0; id < 21; ++id) {
    const size_t r0 = static_cast<size_t>(id) * 239 + 50;
    EXPECT_EQ(series.rows[r0][1], "0");
    EXPECT_EQ(series.rows[r0][ff], fingers.at({id, "ff"}).at("pdc_0")) << id;
    EXPECT_EQ(series.rows[r0][rf], fingers.at({id, "rf"}).at("pdc_0")) << id;
  }
  // At the end of the forward push (t_rel 0.76, near t*) the yaw relative to
  // R_ref is pushes.csv's yaw_deg of R(t*): the rotation is flat there.
  const CsvTable pushes = read_csv((out / "pushes.csv").string());
  const int yaw = series.require_column("yaw_deg");
  for (size_t i = 0; i < pushes.rows.size(); ++i) {
    const double at_peak = pushes.number(i, pushes.require_column("yaw_deg"));
    const double y = series.number(i * 239 + 50 + 38, yaw);
    EXPECT_NEAR(y, at_peak, 0.05 * std::fabs(at_peak) + 0.1) << i;
  }

  // signals.csv: from the first to the last instant of either stream.
  const CsvTable signals = read_csv((out / "signals.csv").string());
  const CsvTable biotac = read_csv((session / "biotac.csv").string());
  const CsvTable track = read_csv((out / "track.csv").string());
  const int bt = biotac.require_column("t"), tt = track.require_column("t");
  const double first = std::min(biotac.number(0, bt), track.number(0, tt));
  const double last = std::max(biotac.number(biotac.rows.size() - 1, bt),
                               track.number(track.rows.size() - 1, tt));
  EXPECT_EQ(signals.header[0], "t");
  const double t0 = signals.number(0, 0);
  const double t1 = signals.number(signals.rows.size() - 1, 0);
  EXPECT_GE(t0, first - 1e-9);
  EXPECT_LT(t0, first + 0.02);
  EXPECT_LE(t1, last + 1e-9);
  EXPECT_GT(t1, last - 0.02);
  EXPECT_EQ(signals.rows.size(),
            static_cast<size_t>(std::lround((t1 - t0) * 50)) + 1);
}

// A session without spring_finger gives the pushes.csv it gave before the
// fingers were read: the same bytes less the spring_pdc column.
TEST(FingerSessions, WithoutSpringFingerPushesCsvHasNoSpringPdc) {
  const fs::path session = hybrid_distance_session();
  const fs::path copy = test::fresh_dir("fingers-no-spring") / "session";
  fs::copy(session, copy, fs::copy_options::recursive);
  std::string yaml = test::read_text(copy / "session.yaml");
  const size_t at = yaml.find("spring_finger: rf\n");
  ASSERT_NE(at, std::string::npos) << yaml;
  yaml.erase(at, std::string("spring_finger: rf\n").size());
  test::write_text(copy / "session.yaml", yaml);
  const fs::path out = copy.parent_path() / "x";
  const test::RunResult r = test::run(test::pushlab() + " extract " + q(copy) +
                                      " -o " + q(out) + " -q -j 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const CsvTable with =
      read_csv((extracted_hybrid_distance() / "x" / "pushes.csv").string());
  const CsvTable without = read_csv((out / "pushes.csv").string());
  const int spring = with.require_column("spring_pdc");
  EXPECT_EQ(without.column("spring_pdc"), -1);
  ASSERT_EQ(without.header.size() + 1, with.header.size());
  ASSERT_EQ(without.rows.size(), with.rows.size());
  for (size_t i = 0; i < with.rows.size(); ++i) {
    std::vector<std::string> row = with.rows[i];
    row.erase(row.begin() + spring);
    EXPECT_EQ(without.rows[i], row) << i;
  }
  // fingers.csv does not depend on spring_finger but for the role.
  std::string a = test::read_text(out / "fingers.csv");
  std::string b =
      test::read_text(extracted_hybrid_distance() / "x" / "fingers.csv");
  for (size_t p = b.find(",spring,"); p != std::string::npos;
       p = b.find(",spring,")) {
    b.replace(p, 8, ",other,");
  }
  EXPECT_EQ(a, b);
}

// Noise-free (--noise 0 writes unquantised PDC): the spring finger's peak is
// truth's spring_pdc and the thumb is index + ring at every instant, up to
// the slow drift (lib/synth/timeline.cc): its slope per finger is below
// 2.5 x 2 pi / 150 + 1 x 2 pi / 40 + 0.012 = 0.274 counts/s, and a value at
// s lies s + 0.15 s from the centre of its baseline.
TEST(FingerSessions, NoiseFreeSpringPeakAndForceBalance) {
  const fs::path dir = test::generated_session(
      "feat-yaw",
      "hybrid-direction --noise 0 --occlusion 0 --duration-scale 0.25 "
      "--pushes 9 --fps 15 --seed 21 --resolution 320x240");
  SessionOpenOptions open;
  open.scan_video = false;
  const Session session = open_session(dir.string(), open);
  const SessionFeatures s =
      compute_session_features(session, test::track_from_truth(dir));
  const CsvTable truth = read_csv((dir / "truth" / "pushes.csv").string());
  ASSERT_EQ(s.pushes.size(), truth.rows.size());
  for (size_t i = 0; i < s.pushes.size(); ++i) {
    const PushFeatures& p = s.pushes[i];
    const FingerFeatures* rf = find_finger(p, "rf");
    const FingerFeatures* ff = find_finger(p, "ff");
    const FingerFeatures* th = find_finger(p, "th");
    ASSERT_TRUE(rf && ff && th);
    ASSERT_TRUE(rf->pdc_peak) << i;
    constexpr double kDrift = 0.274;
    EXPECT_NEAR(*rf->pdc_peak,
                truth.number(i, truth.require_column("spring_pdc")),
                kDrift * (*rf->t_peak + 0.15))
        << i;
    const auto& samples = session.manifest.timing.samples_s;
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(*th->pdc[k], *ff->pdc[k] + *rf->pdc[k],
                  3 * kDrift * (samples[k] + 0.15))
          << i << " " << k;
    }
  }
}

}  // namespace
}  // namespace pushlab
