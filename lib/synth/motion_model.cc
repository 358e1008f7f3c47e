#include "pushlab/synth/motion_model.h"

#include <algorithm>
#include <cmath>

#include "pushlab/stats/angles.h"

namespace pushlab {
namespace {

double gauss2(double dx, double dy, double sx, double sy) {
  return std::exp(-0.5 * (dx * dx / (sx * sx) + dy * dy / (sy * sy)));
}

// The linear distance law pk1 = 3.79 P_l - 10.75 holds over the thesis's
// range (4..10 mm); below it the rising speed stays small and positive.
double soft_floor(double value, double floor) {
  return value >= floor ? value : floor * std::exp((value - floor) / floor);
}

LawValues yaw_laws(const Protocol& p, double theta, double alpha, double pl) {
  LawValues v{};
  if (p.support_model == "enhanced" || p.support_model == "virtual-frame") {
    // Sections 4.8-4.9: rotation grows with the push until the hand's limit;
    // enhanced reaches 18 deg with 4.6 mm, virtual frame 12 deg with 3.7 mm.
    const bool enhanced = p.support_model == "enhanced";
    v.delta_deg = (enhanced ? 18.0 : 12.0) * pl / 16.0;
    v.trans_mm = v.delta_deg * (enhanced ? 4.6 / 18.0 : 3.7 / 12.0);
  } else {
    // delta = A(P_l) h(theta) cos(alpha - 12.6 deg): the direction law of
    // section 4.6.1 (A = 5.1 deg at theta = -30, P_l = 8 mm) and the distance
    // law delta = 0.61 P_l - 0.36 at P_d = (0, 0) (section 4.4). h peaks at
    // theta = -30 (the best direction of section 4.5) with h(0) = 1.
    const double a_dist = (0.61 * pl - 0.36) / std::cos(12.6 * kRadPerDeg);
    const double h_peak =
        5.1 / ((0.61 * 8 - 0.36) / std::cos(12.6 * kRadPerDeg));
    const double h =
        h_peak * std::exp(-std::log(h_peak) * std::fabs(theta + 30.0) / 30.0);
    v.delta_deg = a_dist * h * std::cos((alpha - 12.6) * kRadPerDeg);
    // Position error grows linearly with the push: 1.2 mm at 10 mm (4.6.2).
    v.trans_mm = 0.12 * pl * (1.0 + 0.004 * std::fabs(theta + 30.0));
  }
  // Axes spread in a plane (Fig. 4.25): the roll part grows with theta.
  const double beta = 0.5 * (theta + 30.0) * kRadPerDeg;
  v.axis = Eigen::Vector3d(std::tan(beta), 0.0, -1.0).normalized();

  const double pk1_lin = 3.79 * pl - 10.75;
  v.pk1 = soft_floor(pk1_lin, 2.0) * (1.0 + 0.006 * alpha - 0.003 * theta);
  // Two haptic bumps (Fig. 4.23a): around (-30, 15) and (30, 30).
  const double bump = std::max(gauss2(theta + 30, alpha - 15, 25, 20),
                               0.85 * gauss2(theta - 30, alpha - 30, 25, 20));
  v.pk2 = (pl / 8.0) * (18.0 * bump - 8.0);
  v.pk4 = 3.0 + 0.2 * pl +
          3.0 * (std::pow(theta / 60.0, 4) + std::pow((alpha + 15) / 45.0, 4));
  return v;
}

LawValues pitch_laws(const Protocol&, double theta, double alpha, double pl) {
  LawValues v{};
  // A smooth plateau around (90, -30) (Fig. 4.19), 3.3 deg at 4 mm there.
  v.delta_deg =
      (0.9 * pl - 0.3) * (0.55 + 0.45 * gauss2(theta - 90, alpha + 30, 45, 40));
  v.trans_mm = 0.1 * pl * (1.0 + 0.003 * std::fabs(theta - 90.0));
  // Axes cluster in a small cone around -Y (Fig. 4.20).
  v.axis = Eigen::Vector3d(0.15 * (theta - 90) / 30.0, -1.0,
                           0.08 * (alpha + 30) / 45.0)
               .normalized();
  // (pk1 + pk2) grows with alpha (Fig. 4.28); bumps at (90, -30) and
  // (105, 15) (Fig. 4.18c).
  const double s = pl / 4.0;
  v.pk1 = s * (40.0 + 0.25 * (alpha + 22.5) +
               3.0 * std::sin((theta - 90) * kRadPerDeg * 2));
  const double bump = std::max(gauss2(theta - 90, alpha + 30, 15, 18),
                               0.8 * gauss2(theta - 105, alpha - 15, 15, 18));
  v.pk2 = s * (-20.0 + 16.0 * (1.0 - bump));
  v.pk4 = 5.5 + 0.1 * pl +
          4.0 * (std::pow((theta - 90) / 30.0, 4) +
                 std::pow((alpha + 22.5) / 37.5, 4));
  return v;
}

// The dangerous corners of the grid, where slips happen now and then.
double slip_probability(const Protocol& p, double theta, double alpha,
                        double pl) {
  double edge;
  if (p.manipulation == "pitch") {
    edge =
        std::max(std::fabs(theta - 90) / 30.0, std::fabs(alpha + 22.5) / 37.5);
  } else {
    edge = std::max(std::fabs(theta) / 60.0, std::fabs(alpha + 15) / 45.0);
  }
  const double corner = std::clamp((edge - 0.85) / 0.15, 0.0, 1.0);
  return 0.35 * corner * std::clamp(pl / 8.0, 0.5, 1.25);
}

}  // namespace

double minimum_jerk(double tau) {
  tau = std::clamp(tau, 0.0, 1.0);
  return tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
}

LawValues law_values(const Protocol& protocol, double theta_deg,
                     double alpha_deg, double distance_mm) {
  return protocol.manipulation == "pitch"
             ? pitch_laws(protocol, theta_deg, alpha_deg, distance_mm)
             : yaw_laws(protocol, theta_deg, alpha_deg, distance_mm);
}

PushOutcome draw_push_outcome(const Protocol& protocol, const PlannedPush& push,
                              double variation, std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const LawValues law =
      law_values(protocol, push.theta_deg, push.alpha_deg, push.distance_mm);
  PushOutcome out;

  // Rotation: the law's angle about the expected axis with ~2 % variation,
  // the axis jittered by ~1.5 deg.
  const Eigen::Vector3d expected(protocol.expected_axis[0],
                                 protocol.expected_axis[1],
                                 protocol.expected_axis[2]);
  const double delta = law.delta_deg * (1.0 + 0.02 * variation * normal(rng));
  Eigen::Vector3d axis = law.axis;
  axis += 0.026 * variation *
          Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
  axis.normalize();
  // delta is the projection on the expected axis: |V_r| = delta / cos.
  const double along = std::max(axis.dot(expected), 0.2);
  out.rotation_vector = axis * (delta * kRadPerDeg / along);

  // Translation of the object centre, mostly in the face plane.
  const double psi =
      (push.theta_deg + 20.0) * kRadPerDeg + 0.2 * variation * normal(rng);
  const double trans = law.trans_mm * (1.0 + 0.05 * variation * normal(rng));
  out.translation_mm =
      trans * Eigen::Vector3d(std::cos(psi), std::sin(psi), 0.25).normalized();

  out.pk1 = law.pk1 * (1.0 + 0.03 * variation * normal(rng));
  out.pk2 = law.pk2 + 1.0 * variation * normal(rng);
  out.pk4 = law.pk4 + 0.5 * variation * normal(rng);
  // Pitch pushes beyond theta = 100 meet the thumb's TF2 joint limit: the
  // valley of Fig. 4.10(b, d).
  if (protocol.manipulation == "pitch" && push.theta_deg >= 100.0) {
    out.valley = 0.3 * 1.7 * std::fabs(out.pk1);
  }

  const double p_slip = variation > 0
                            ? slip_probability(protocol, push.theta_deg,
                                               push.alpha_deg, push.distance_mm)
                            : 0.0;
  if (uniform(rng) < p_slip || push.disturbed) {
    out.slip = true;
    out.pk4 += 15.0 + 20.0 * uniform(rng);
    // The object does not come back: 1.5-3 deg left about the push axis.
    const double residual_deg = 1.5 + 1.5 * uniform(rng);
    out.residual_rotation =
        out.rotation_vector.normalized() * residual_deg * kRadPerDeg;
    out.residual_translation_mm = 0.3 * out.translation_mm;
  }

  if (!protocol.spring_finger.empty()) {
    out.spring_disp_mm =
        0.6 * std::fabs(delta) + 1.0 + 0.05 * variation * normal(rng);
    out.spring_pdc =
        6.76 * out.spring_disp_mm - 7.0 + 1.5 * variation * normal(rng);
  }
  return out;
}

}  // namespace pushlab
