// The propagation of the frames' pose sd through the smoothing to track.csv
// and to the push features' sd (docs/methods.md section 1, "Uncertainty"),
// by Monte Carlo: a generated session's true track (truth/poses.csv) plus
// errors drawn at the frames' stated sd, independent or correlated between
// neighbouring frames, smoothed and turned into features; the z-scores
// against the true track's frames and features must have an sd in
// [0.8, 1.25].
#include "pushlab/features/pose_uncertainty.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "pushlab/features/push_features.h"
#include "pushlab/io/session.h"
#include "pushlab/stats/local_polynomial.h"
#include "pushlab/track/temporal_smoothing.h"
#include "test_support.h"
#include "truth_track.h"
#include "z_scores.h"

namespace pushlab {
namespace {

// The true track plus AR(1) errors of lag-one correlation phi, with
// heteroscedastic sd (the tilt axes ten times the viewing axis, as for a
// near-frontal tag).
Track noisy_track(const Track& truth, double phi, std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Track track = truth;
  Eigen::Matrix<double, 6, 1> state;
  for (size_t i = 0; i < track.frames.size(); ++i) {
    TrackedFrame& f = track.frames[i];
    const double scale = 1 + 0.5 * std::sin(2 * M_PI * f.t / 3.0);
    f.rotation_sd_rad = Eigen::Vector3d(5e-4, 5e-4, 5e-5) * scale;
    f.position_sd_m = Eigen::Vector3d(1.2e-5, 1.2e-5, 1e-5) * scale;
    Eigen::Matrix<double, 6, 1> u;
    for (int c = 0; c < 6; ++c) u[c] = normal(rng);
    state = i == 0 ? u : phi * state + std::sqrt(1 - phi * phi) * u;
    const Eigen::Vector3d e = state.head<3>().cwiseProduct(f.rotation_sd_rad);
    f.rotation = f.rotation * rotation_matrix(e);
    f.position_m += state.tail<3>().cwiseProduct(f.position_sd_m);
  }
  return track;
}

struct Case {
  const char* name;
  const char* args;
};

const Case kCases[] = {
    {"extract-small",
     "hybrid-direction --noise 0 --occlusion 0 --duration-scale 0.25 "
     "--pushes 4 --fps 10 --seed 41 --resolution 320x240"},
    {"uncertainty-pitch-30fps",
     "multi-direction --manipulation pitch --noise 0 --occlusion 0 "
     "--duration-scale 0.25 --pushes 4 --fps 30 --seed 42 "
     "--resolution 320x240"},
};

test::Calibration monte_carlo(double phi, int draws) {
  test::Calibration c;
  std::mt19937_64 rng(7);
  for (const Case& k : kCases) {
    const auto dir = test::generated_session(k.name, k.args);
    const Session session = open_session(dir.string());
    const Track truth = test::track_from_truth(dir);
    std::vector<Eigen::Matrix3d> rotation;
    std::vector<Eigen::Vector3d> position;
    for (const TrackedFrame& f : truth.frames) {
      rotation.push_back(f.rotation);
      position.push_back(f.position_m);
    }
    std::vector<VisualFeatures> true_features;
    for (const PushFeatures& p :
         compute_session_features(session, truth).pushes) {
      true_features.push_back(p.visual);
    }
    for (int d = 0; d < draws; ++d) {
      Track track = noisy_track(truth, phi, rng);
      smooth_track(track.frames);
      test::add_frame_errors(c, track, rotation, position,
                             [](size_t) { return true; });
      test::add_push_errors(c, compute_session_features(session, track),
                            true_features);
    }
  }
  return c;
}

void expect_calibrated(const test::ZScores& z, size_t min_n,
                       const std::string& what) {
  EXPECT_GE(z.z.size(), min_n) << what;
  EXPECT_GE(z.sd(), 0.8) << what;
  EXPECT_LE(z.sd(), 1.25) << what;
}

void expect_calibrated(const test::Calibration& c, const std::string& what) {
  for (int k = 0; k < 3; ++k) {
    expect_calibrated(c.rotation[k], 2000,
                      what + " rotation " + std::to_string(k));
    expect_calibrated(c.position[k], 2000,
                      what + " position " + std::to_string(k));
    expect_calibrated(c.vr[k], 100, what + " vr " + std::to_string(k));
  }
  expect_calibrated(c.delta, 100, what + " delta");
  expect_calibrated(c.trans, 100, what + " trans");
}

TEST(PoseUncertainty, IndependentFrameErrors) {
  const test::Calibration c = monte_carlo(0.0, 20);
  test::print_calibration("independent errors", c);
  expect_calibrated(c, "independent");
}

// Errors of neighbouring frames correlated as measured on rendered video
// (lag-one correlation 0.2-0.5 at 10 fps): the smoothing must not average
// them as if independent.
TEST(PoseUncertainty, CorrelatedFrameErrors) {
  const test::Calibration c = monte_carlo(0.5, 20);
  test::print_calibration("AR(1) errors, lag-one correlation 0.5", c);
  expect_calibrated(c, "correlated");
}

// Closed forms of the kernel: a local constant (degree 0) on the grid
// -1, 0, 1 with tricube weights w = (t, 1, t), t = tricube(1/h).
TEST(PoseUncertainty, KernelAutocovariance) {
  const double h = 1.5, t = tricube(1 / h);
  const std::vector<double> r = local_fit_autocovariance(h, 0, 3);
  const double s = 1 + 2 * t;
  ASSERT_EQ(r.size(), 4u);
  EXPECT_NEAR(r[0], (1 + 2 * t * t) / (s * s), 1e-12);
  EXPECT_NEAR(r[1], 2 * t / (s * s), 1e-12);
  EXPECT_NEAR(r[2], t * t / (s * s), 1e-12);
  EXPECT_EQ(r[3], 0);
}

// J_r^-1 against the definition: log(exp(v) exp(e)) - v = J_r^-1 e + O(e^2).
TEST(PoseUncertainty, InverseRightJacobian) {
  const Eigen::Vector3d v(0.3, -0.5, 0.9), e(1e-6, -2e-6, 1.5e-6);
  const Eigen::Vector3d moved =
      rotation_vector(rotation_matrix(v) * rotation_matrix(e)) - v;
  EXPECT_LT((moved - inverse_right_jacobian(v) * e).norm(), 1e-11);
}

}  // namespace
}  // namespace pushlab

namespace pushlab {
namespace {

// A still object measured with errors far below rounding of its position's
// scale: at the segment's first frame the local fit passes through the
// measurement (expected residual variance ~1e-42), whose rounding residual
// once read as a fit bias of millimetres and made the smoothed sd of the
// frames beside it 17 mm where the measurement sd is 7 um. No smoothed sd
// may exceed what the local fit of still frames can make of them: the
// largest measurement sd.
TEST(PoseUncertainty, StillTrackKeepsItsSdAtASegmentsEnd) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<TrackedFrame> frames(60);
  for (size_t i = 0; i < frames.size(); ++i) {
    TrackedFrame& f = frames[i];
    f.frame = static_cast<long>(i);
    f.t = 0.1 * static_cast<double>(i);
    f.detected = true;
    f.rotation_sd_rad = Eigen::Vector3d(8e-4, 2e-4, 3e-5);
    f.position_sd_m = Eigen::Vector3d(4e-9, 1.6e-8, 7e-9);
    f.position_m = Eigen::Vector3d(0.0039, -0.0046, 0.2593) +
                   Eigen::Vector3d(normal(rng), normal(rng), normal(rng))
                       .cwiseProduct(f.position_sd_m);
  }
  smooth_track(frames);
  for (const TrackedFrame& f : frames) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_LE(f.position_sd_m[c], 7e-9 * 4) << f.frame << " axis " << c;
      EXPECT_LE(f.rotation_sd_rad[c], 8e-4 * 2) << f.frame << " axis " << c;
    }
  }
}

// A still track of n frames at 30 fps with a constant sd: position x
// measured with error sd (w common + sqrt(1 - w^2) own), w = shared[i],
// common one draw for the track and own one per frame.
std::vector<TrackedFrame> still_track(size_t n, double sd,
                                      const std::vector<double>& shared,
                                      std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const double common = normal(rng);
  std::vector<TrackedFrame> frames(n);
  for (size_t i = 0; i < n; ++i) {
    TrackedFrame& f = frames[i];
    f.frame = static_cast<long>(i);
    f.t = static_cast<double>(i) / 30;
    f.detected = true;
    f.rotation_sd_rad = Eigen::Vector3d::Constant(1e-3);
    f.position_sd_m = Eigen::Vector3d::Constant(sd);
    const double w = shared[i];
    f.position_m = Eigen::Vector3d(0, 0, 0.3);
    f.position_m.x() += sd * (w * common + std::sqrt(1 - w * w) * normal(rng));
  }
  return frames;
}

// Fewer than 20 residuals cannot tell shared errors from independent ones:
// the smoothing then takes them as shared and keeps the sd (with a constant
// sd, the fit's weights summing to 1 give exactly the measurement's).
// Treating them as independent understated the sd of a hand-held camera's
// short segments (visp-rbt-a, README "Precision on real images").
TEST(PoseUncertainty, TooShortATrackToCalibrateKeepsItsSd) {
  std::mt19937_64 rng(3);
  std::vector<TrackedFrame> frames =
      still_track(12, 2e-5, std::vector<double>(12, 0.0), rng);
  smooth_track(frames);
  for (const TrackedFrame& f : frames) {
    EXPECT_NEAR(f.position_sd_m.x(), 2e-5, 1e-12) << f.frame;
    EXPECT_NEAR(f.rotation_sd_rad.x(), 1e-3, 1e-12) << f.frame;
    EXPECT_DOUBLE_EQ(f.smoothing.shared[3], 1.0) << f.frame;
  }
}

// Each smoothed frame reads the residuals around it: in a track whose first
// half has wholly shared errors and whose second half independent ones, the
// first half keeps the measurement's sd and the second half's sd is
// averaged down with its errors. One ratio for the whole track (its median,
// ~0 here) gave both halves the measurement's sd. The reading is shrunk by
// its own noise toward the track's ratio, so the second half's sd stays a
// little conservative (z-score sd 0.79).
TEST(PoseUncertainty, EachFrameReadsItsOwnResiduals) {
  std::mt19937_64 rng(11);
  const size_t n = 400;
  std::vector<double> shared(n, 1.0);
  for (size_t i = n / 2; i < n; ++i) shared[i] = 0.0;
  test::ZScores z_shared, z_independent;
  double sd_shared = 0, sd_independent = 0, n_shared = 0, n_independent = 0;
  for (int draw = 0; draw < 40; ++draw) {
    std::vector<TrackedFrame> frames = still_track(n, 2e-5, shared, rng);
    smooth_track(frames);
    // Away from the halves' border and the ends, by a window and more.
    for (size_t i = 20; i < n - 20; ++i) {
      if (i > n / 2 - 20 && i < n / 2 + 20) continue;
      const TrackedFrame& f = frames[i];
      (i < n / 2 ? z_shared : z_independent)
          .add(f.position_m.x(), f.position_sd_m.x());
      if (draw == 0) {
        (i < n / 2 ? sd_shared : sd_independent) += f.position_sd_m.x();
        (i < n / 2 ? n_shared : n_independent) += 1;
      }
    }
  }
  sd_shared /= n_shared;
  sd_independent /= n_independent;
  std::printf(
      "shared half: sd %.3g, z sd %.2f; independent half: sd %.3g, "
      "z sd %.2f\n",
      sd_shared, z_shared.sd(), sd_independent, z_independent.sd());
  EXPECT_NEAR(sd_shared, 2e-5, 0.1 * 2e-5);
  EXPECT_GE(z_shared.sd(), 0.8);
  EXPECT_LE(z_shared.sd(), 1.25);
  EXPECT_LT(sd_independent, 0.8 * sd_shared);
  EXPECT_GE(z_independent.sd(), 0.75);
  EXPECT_LE(z_independent.sd(), 1.25);
}

// The correlation of smoothed frames whose rho differ is a correlation:
// over 40 frames of one segment with rho alternating 1 and 0 the matrix of
// the frames' error covariances has no negative eigenvalue (the pair's mean
// rho in the equal-rho formula gave -0.92 of the largest); with one rho for
// all it is (rho o + (1 - rho) R_k) / (rho + (1 - rho) R_0).
TEST(PoseUncertainty, FramesOfDifferentSharingHaveAValidCorrelation) {
  const double fps = 30, half = 0.15;
  const int n = 40;
  const std::vector<double> r = local_fit_autocovariance(half * fps, 2, 20);
  for (const bool alternate : {true, false}) {
    std::vector<TrackedFrame> frames(n);
    for (int i = 0; i < n; ++i) {
      TrackedFrame& f = frames[i];
      f.frame = i;
      f.t = i / fps;
      f.detected = true;
      f.rotation_sd_rad = Eigen::Vector3d::Constant(1e-3);
      f.smoothing = {0, half, 1 / fps, 2};
      f.smoothing.shared.setConstant(alternate ? (i % 2 ? 1.0 : 0.0) : 0.6);
    }
    Eigen::MatrixXd c(n, n);
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < n; ++k) {
        c(i, k) = rotation_error_covariance({{&frames[i]}, {1.0}},
                                            {{&frames[k]}, {1.0}})[0] /
                  1e-6;
      }
    }
    if (alternate) {
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(c);
      EXPECT_GE(eig.eigenvalues().minCoeff(), -1e-9);
    } else {
      for (int lag = 1; lag < 12; ++lag) {
        const double o = std::max(0.0, 1 - lag / (2 * half * fps));
        const double rk = lag < static_cast<int>(r.size()) ? r[lag] : 0.0;
        EXPECT_NEAR(c(10, 10 + lag), (0.6 * o + 0.4 * rk) / (0.6 + 0.4 * r[0]),
                    1e-12)
            << "lag " << lag;
      }
    }
  }
}

}  // namespace
}  // namespace pushlab
