// truth/pushes.csv holds the features of docs/methods.md section 1 computed
// from the noise-free signals. With --noise 0 the session's own biotac.csv and
// truth/poses.csv are those signals: this test recomputes every feature from
// them with its own code and compares.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>
#include <map>

#include "pushlab/io/csv_reader.h"
#include "test_support.h"

namespace pushlab {
namespace {

struct Track {
  std::vector<double> t;
  std::vector<Eigen::Matrix3d> r;
  std::vector<Eigen::Vector3d> p;
};

Track read_track(const std::filesystem::path& file) {
  const CsvTable c = read_csv(file.string());
  Track track;
  for (size_t i = 0; i < c.rows.size(); ++i) {
    track.t.push_back(c.number(i, c.require_column("t")));
    const Eigen::Vector3d v(c.number(i, c.require_column("rx")),
                            c.number(i, c.require_column("ry")),
                            c.number(i, c.require_column("rz")));
    const double a = v.norm();
    track.r.push_back(a > 0 ? Eigen::AngleAxisd(a, v / a).toRotationMatrix()
                            : Eigen::Matrix3d::Identity());
    track.p.emplace_back(c.number(i, c.require_column("tx")),
                         c.number(i, c.require_column("ty")),
                         c.number(i, c.require_column("tz")));
  }
  return track;
}

// Mean of samples within 25 ms, else linear interpolation (no gaps here).
double sample(const std::vector<double>& t, const std::vector<double>& y,
              double at) {
  double sum = 0;
  int n = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i] >= at - 0.025 && t[i] <= at + 0.025) {
      sum += y[i];
      ++n;
    }
  }
  if (n > 0) return sum / n;
  for (size_t i = 1; i < t.size(); ++i) {
    if (t[i] >= at) {
      return y[i - 1] + (at - t[i - 1]) / (t[i] - t[i - 1]) * (y[i] - y[i - 1]);
    }
  }
  return NAN;
}

void check_session(const std::string& name, const std::string& args) {
  const auto dir = test::generated_session(name, args);
  const CsvTable bt = read_csv((dir / "biotac.csv").string());
  const CsvTable pushes = read_csv((dir / "pushes.csv").string());
  const CsvTable truth = read_csv((dir / "truth" / "pushes.csv").string());
  const Track track = read_track(dir / "truth" / "poses.csv");
  const std::string yaml = test::read_text(dir / "session.yaml");
  const bool pitch = yaml.find("manipulation: pitch") != std::string::npos;
  const std::string finger = pitch ? "th" : "ff";
  const double k = std::stod(yaml.substr(yaml.find("duration_scale: ") + 16));
  const Eigen::Vector3d axis =
      pitch ? Eigen::Vector3d(0, -1, 0) : Eigen::Vector3d(0, 0, -1);

  std::vector<double> t, y;
  for (size_t i = 0; i < bt.rows.size(); ++i) {
    t.push_back(bt.number(i, bt.require_column("t")));
    y.push_back(bt.number(i, bt.require_column(finger + "_pdc")));
  }
  ASSERT_EQ(pushes.rows.size(), truth.rows.size());
  ASSERT_GT(truth.rows.size(), 3u);
  for (size_t row = 0; row < pushes.rows.size(); ++row) {
    const double t0 = pushes.number(row, pushes.require_column("t_start"));
    double base = 0;
    int n = 0;
    for (size_t i = 0; i < t.size(); ++i) {
      if (t[i] >= t0 - 0.3 && t[i] <= t0) {
        base += y[i];
        ++n;
      }
    }
    base /= n;
    const double s[4] = {0, 1.7 * k, 3.5 * k, 7.0 * k};
    double p[4];
    for (int j = 0; j < 4; ++j) p[j] = sample(t, y, t0 + s[j]) - base;
    auto truth_value = [&](const char* column) {
      return truth.number(row, truth.require_column(column));
    };
    const double pk1 = (p[1] - p[0]) / (s[1] - s[0]);
    // The log holds PDC to the last digit (the shortest round-trip form):
    // only the order of the sums differs.
    EXPECT_NEAR(truth_value("pk1"), pk1, 1e-9) << row;
    EXPECT_NEAR(truth_value("pk2"), (p[2] - p[1]) / (s[2] - s[1]), 1e-9) << row;
    EXPECT_NEAR(truth_value("pk3"), (p[3] - p[2]) / (s[3] - s[2]), 1e-9) << row;
    EXPECT_NEAR(truth_value("pk4"), p[3], 1e-9) << row;

    // Visual: reference = chordal mean over [-0.5, 0] s; V_r at max |v|.
    Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
    Eigen::Vector3d p_ref = Eigen::Vector3d::Zero();
    int m = 0;
    for (size_t i = 0; i < track.t.size(); ++i) {
      if (track.t[i] >= t0 - 0.5 && track.t[i] <= t0) {
        sum += track.r[i];
        p_ref += track.p[i];
        ++m;
      }
    }
    ASSERT_GT(m, 0);
    p_ref /= m;
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(
        sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Matrix3d r_ref = svd.matrixU() * svd.matrixV().transpose();
    Eigen::Vector3d best = Eigen::Vector3d::Zero();
    double trans = 0;
    for (size_t i = 0; i < track.t.size(); ++i) {
      if (track.t[i] < t0 || track.t[i] > t0 + 7.0 * k) continue;
      const Eigen::AngleAxisd aa(r_ref.transpose() * track.r[i]);
      const Eigen::Vector3d v = aa.axis() * aa.angle();
      if (v.norm() > best.norm()) best = v;
      trans = std::max(trans, (track.p[i] - p_ref).norm() * 1000);
    }
    EXPECT_NEAR(truth_value("vr_x"), best.x(), 1e-7) << row;
    EXPECT_NEAR(truth_value("vr_y"), best.y(), 1e-7) << row;
    EXPECT_NEAR(truth_value("vr_z"), best.z(), 1e-7) << row;
    EXPECT_NEAR(truth_value("delta_deg"), best.dot(axis) * 180 / M_PI, 1e-5)
        << row;
    EXPECT_NEAR(truth_value("rot_deg"), best.norm() * 180 / M_PI, 1e-5) << row;
    EXPECT_NEAR(truth_value("trans_mm"), trans, 1e-5) << row;
  }
}

TEST(SynthTruth, YawFeaturesMatchTheNoiseFreeSignals) {
  check_session(
      "truth-yaw",
      "hybrid-direction --noise 0 --occlusion 0 --duration-scale 0.25 "
      "--pushes 9 --fps 15 --seed 21 --resolution 320x240");
}

TEST(SynthTruth, PitchFeaturesMatchTheNoiseFreeSignals) {
  check_session("truth-pitch",
                "multi-direction --manipulation pitch --noise 0 --occlusion 0 "
                "--duration-scale 0.3 --pushes 8 --fps 15 --seed 22 "
                "--resolution 320x240");
}

// The thesis's laws survive the generator: on a multi-distance session the
// truth features follow pk1 = 3.79 P_l - 10.75 and delta = 0.61 P_l - 0.36
// (least squares over the 21 pushes, here without push-to-push variation).
TEST(SynthTruth, MultiDistanceTruthFollowsTheDistanceLaws) {
  const auto dir = test::generated_session(
      "truth-distance",
      "multi-distance --noise 0 --variation 0 --occlusion 0 "
      "--duration-scale 1 --fps 5 --seed 23 "
      "--resolution 320x240");
  const CsvTable pushes = read_csv((dir / "pushes.csv").string());
  const CsvTable truth = read_csv((dir / "truth" / "pushes.csv").string());
  for (size_t row = 0; row < truth.rows.size(); ++row) {
    const double pl = pushes.number(row, pushes.require_column("distance_mm"));
    // The BioTac's drift (part of the signal: its slope is bounded by
    // 2.5*2pi/150 + 1*2pi/40 + 0.012 < 0.3 counts/s) is all that separates
    // pk1 from the law at the thesis's own timing.
    EXPECT_NEAR(truth.number(row, truth.require_column("pk1")),
                3.79 * pl - 10.75, 0.3)
        << row;
    // Frames at 5 fps sample the peak rotation to within a fraction of a
    // percent (the peak is flat: minimum-jerk has zero slope there).
    EXPECT_NEAR(truth.number(row, truth.require_column("delta_deg")),
                0.61 * pl - 0.36, 0.02 * (0.61 * pl - 0.36))
        << row;
  }
}

}  // namespace
}  // namespace pushlab
