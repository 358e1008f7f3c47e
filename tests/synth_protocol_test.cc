// The generator follows the thesis: protocols of chapter 4 / section 5.2.2
// and the laws of docs/methods.md sections 2-3, checked against closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "pushlab/synth/biotac_model.h"
#include "pushlab/synth/motion_model.h"
#include "pushlab/synth/protocol.h"
#include "pushlab/synth/timeline.h"

namespace pushlab {
namespace {

constexpr double kDeg = M_PI / 180.0;

TEST(Protocol, YawMultiDirectionIsTheNineBySevenGridInThesisOrder) {
  const Protocol p = make_protocol("multi-direction", "yaw");
  ASSERT_EQ(p.pushes.size(), 63u);
  EXPECT_EQ(p.pushes.front().theta_deg, -60);
  EXPECT_EQ(p.pushes.front().alpha_deg, -60);
  EXPECT_EQ(p.pushes.back().theta_deg, 60);
  EXPECT_EQ(p.pushes.back().alpha_deg, 30);
  for (const auto& push : p.pushes) EXPECT_EQ(push.distance_mm, 8);
  EXPECT_EQ(p.push_finger, "ff");
  EXPECT_EQ(p.support_model, "hybrid");
}

TEST(Protocol, PitchMultiDirectionStartsAt60And15EndsAt120AndMinus60) {
  const Protocol p = make_protocol("multi-direction", "pitch");
  ASSERT_EQ(p.pushes.size(), 30u);
  EXPECT_EQ(p.pushes.front().theta_deg, 60);
  EXPECT_EQ(p.pushes.front().alpha_deg, 15);
  EXPECT_EQ(p.pushes.back().theta_deg, 120);
  EXPECT_EQ(p.pushes.back().alpha_deg, -60);
  EXPECT_EQ(p.pushes[0].distance_mm, 4);
  EXPECT_EQ(p.push_finger, "th");
}

TEST(Protocol, DistanceHybridAndDensityProtocols) {
  const Protocol md = make_protocol("multi-distance", "");
  ASSERT_EQ(md.pushes.size(), 21u);
  std::map<int, int> per_sequence;
  for (const auto& push : md.pushes) ++per_sequence[push.sequence];
  EXPECT_EQ(per_sequence, (std::map<int, int>{{0, 7}, {1, 7}, {2, 7}}));
  EXPECT_EQ(md.pushes[0].distance_mm, 4);
  EXPECT_EQ(md.pushes[6].distance_mm, 10);

  const Protocol hd = make_protocol("hybrid-direction", "");
  ASSERT_EQ(hd.pushes.size(), 27u);
  for (const auto& push : hd.pushes) EXPECT_EQ(push.theta_deg, -30);

  const Protocol hl = make_protocol("hybrid-distance", "");
  ASSERT_EQ(hl.pushes.size(), 21u);
  EXPECT_EQ(hl.spring_finger, "rf");

  // Algorithm 1: P_l outermost, then theta, then alpha.
  const Protocol d = make_protocol("density", "");
  ASSERT_EQ(d.pushes.size(), 9u * 9u * 9u);
  EXPECT_EQ(d.pushes[1].alpha_deg, -45);
  EXPECT_EQ(d.pushes[9].theta_deg, -45);
  EXPECT_EQ(d.pushes[81].distance_mm, 3);

  EXPECT_THROW(make_protocol("multi-directoin", ""), std::invalid_argument);
}

TEST(Laws, DistanceLawsOfSection44HoldExactlyWithoutVariation) {
  const Protocol p = make_protocol("multi-distance", "yaw");
  for (double pl = 4; pl <= 10; pl += 1) {
    const LawValues v = law_values(p, 0, 0, pl);
    EXPECT_NEAR(v.pk1, 3.79 * pl - 10.75, 1e-9) << pl;
    EXPECT_NEAR(v.delta_deg, 0.61 * pl - 0.36, 1e-9) << pl;
  }
}

TEST(Laws, DirectionLawOfSection461) {
  const Protocol p = make_protocol("hybrid-direction", "");
  for (double alpha = -60; alpha <= 60; alpha += 15) {
    EXPECT_NEAR(law_values(p, -30, alpha, 8).delta_deg,
                5.1 * std::cos((alpha - 12.6) * kDeg), 1e-9)
        << alpha;
  }
}

// The rewards of docs/methods.md section 2, computed here from the law values.
double haptic_reward(const LawValues& v, std::array<double, 3> ref,
                     std::array<double, 3> w) {
  const double a = (v.pk1 - ref[0]) / w[0], b = (v.pk2 - ref[1]) / w[1],
               c = (v.pk4 - ref[2]) / w[2];
  return -std::sqrt(a * a + b * b + c * c);
}

TEST(Laws, CombinedRewardPeaksAtTheThesisBestDirections) {
  struct Case {
    std::string manipulation;
    double pl, wv, best_theta, best_alpha;
    std::array<double, 3> ref, w;
    std::vector<double> thetas, alphas;
  };
  const std::vector<Case> cases{{"yaw",
                                 8,
                                 20,
                                 -30,
                                 15,
                                 {20, 10, 0},
                                 {20, 20, 10},
                                 {-60, -45, -30, -15, 0, 15, 30, 45, 60},
                                 {-60, -45, -30, -15, 0, 15, 30}},
                                {"pitch",
                                 4,
                                 0.5,
                                 90,
                                 -30,
                                 {40, -20, 0},
                                 {40, 20, 10},
                                 {60, 75, 90, 105, 120},
                                 {-60, -45, -30, -15, 0, 15}}};
  for (const Case& c : cases) {
    const Protocol p = make_protocol("multi-direction", c.manipulation);
    const Eigen::Vector3d axis(p.expected_axis[0], p.expected_axis[1],
                               p.expected_axis[2]);
    double best = -1e9, bt = 0, ba = 0, best_rh = 0, best_rv = 0;
    for (double theta : c.thetas) {
      for (double alpha : c.alphas) {
        const LawValues v = law_values(p, theta, alpha, c.pl);
        const double rh = haptic_reward(v, c.ref, c.w);
        const double rv = v.delta_deg * kDeg;  // V_r . V_r'
        const double total = rh + c.wv * rv;
        if (total > best) {
          best = total;
          bt = theta;
          ba = alpha;
          best_rh = rh;
          best_rv = rv;
        }
      }
    }
    EXPECT_EQ(bt, c.best_theta) << c.manipulation;
    EXPECT_EQ(ba, c.best_alpha) << c.manipulation;
    if (c.manipulation == "yaw") {
      EXPECT_NEAR(best_rv, 0.086, 0.006);  // max R_V of Fig. 4.24
      EXPECT_NEAR(best_rh, -0.51, 0.08);   // the bump of Fig. 4.23(a)
    } else {
      EXPECT_NEAR(best_rh, -0.6, 0.1);  // Fig. 4.18(c)
    }
  }
}

TEST(Laws, SlipsHappenInTheDangerousCornersOnly) {
  const Protocol p = make_protocol("multi-direction", "yaw");
  std::mt19937_64 rng(1);
  int corner_slips = 0, centre_slips = 0;
  for (int i = 0; i < 400; ++i) {
    PlannedPush corner{60, -60, 8, 0, 0, "", false};
    PlannedPush centre{-15, 0, 8, 0, 0, "", false};
    const PushOutcome a = draw_push_outcome(p, corner, 1.0, rng);
    const PushOutcome b = draw_push_outcome(p, centre, 1.0, rng);
    corner_slips += a.slip;
    centre_slips += b.slip;
    if (a.slip) {
      EXPECT_GT(a.pk4, 15.0);
    }
  }
  EXPECT_GT(corner_slips, 60);
  EXPECT_EQ(centre_slips, 0);
}

TEST(Signals, MinimumJerkAndPchipShapes) {
  EXPECT_DOUBLE_EQ(minimum_jerk(0.5), 0.5);
  EXPECT_DOUBLE_EQ(
      minimum_jerk(0.25),
      10 * std::pow(0.25, 3) - 15 * std::pow(0.25, 4) + 6 * std::pow(0.25, 5));
  const Pchip f({0, 1, 2, 3}, {0, 2, 2, 5});
  EXPECT_DOUBLE_EQ(f(1), 2);
  EXPECT_DOUBLE_EQ(f(3), 5);
  for (double x = 1; x <= 2; x += 0.05) EXPECT_NEAR(f(x), 2.0, 1e-12);
  for (double x = 0; x < 1; x += 0.05) EXPECT_LE(f(x), f(x + 0.05) + 1e-12);

  // The PDC curve passes the four instants with the drawn pk values.
  PushOutcome o;
  o.pk1 = 20;
  o.pk2 = -5;
  o.pk4 = 3;
  const Pchip c = push_finger_curve(o);
  EXPECT_NEAR(c(0.0), 0.0, 1e-12);
  EXPECT_NEAR((c(1.7) - c(0.0)) / 1.7, 20, 1e-9);
  EXPECT_NEAR((c(3.5) - c(1.7)) / 1.8, -5, 1e-9);
  EXPECT_NEAR(c(7.0), 3, 1e-9);
}

TEST(Timeline, ForceBalanceAndRestPoses) {
  const Protocol p = make_protocol("hybrid-distance", "");
  std::mt19937_64 rng(7);
  const Timeline tl(p, 1.0, 0.0, rng);
  const auto& first = tl.pushes().front();
  // Fig. 4.31: thumb ~ index + ring, in zeroed PDC (each finger drifts on
  // its own by well under a count over these few seconds).
  auto zeroed = [&](const std::string& f, double t) {
    return tl.pdc(f, t) - tl.pdc(f, first.t_start - 0.1);
  };
  for (double u : {0.5, 1.5, 3.0, 4.0}) {
    const double t = first.t_start + u;
    EXPECT_NEAR(zeroed("th", t), zeroed("ff", t) + zeroed("rf", t), 1.0) << u;
    if (u >= 1.5) {
      EXPECT_GT(zeroed("th", t), 10.0) << u;
    }
  }
  // Pushes leave at least the window plus 1.5 s before the next one.
  for (size_t i = 1; i < tl.pushes().size(); ++i) {
    EXPECT_GE(tl.pushes()[i].t_start - tl.pushes()[i - 1].t_start, 8.5 - 1e-9);
  }
  // At the end of the forward push the object has turned by V_r.
  Eigen::Matrix3d r0, r1;
  Eigen::Vector3d p0, p1;
  tl.object_pose(first.t_start - 0.2, r0, p0);
  tl.object_pose(first.t_start + 3.0, r1, p1);
  const Eigen::Vector3d v = vector_from_rotation(r0.transpose() * r1);
  EXPECT_NEAR((v - first.outcome.rotation_vector).norm(), 0.0, 1e-9);
  EXPECT_NEAR(
      (r0.transpose() * (p1 - p0) * 1000 - first.outcome.translation_mm).norm(),
      0.0, 1e-9);
}

}  // namespace
}  // namespace pushlab
