#include "pushlab/models/push_support_model.h"

#include <fmt/format.h>

#include <cmath>

#include "pushlab/stats/angles.h"

namespace pushlab {
namespace {

// A denominator this close to zero (relative to its terms) is taken as
// zero: the quantity is undefined for these contacts, not a huge number.
bool vanishes(double value, double scale) {
  return std::fabs(value) <= 1e-12 * std::max(scale, 1e-300);
}

class Builder {
 public:
  explicit Builder(PushSupportPrediction& out) : out_(out) {}
  void add(const std::string& model, const std::string& name,
           const std::string& equation, std::optional<double> value,
           const std::string& unit, const std::string& description) {
    if (value) *value += 0.0;  // no "-0" in the outputs
    out_.quantities.push_back(
        {model, name, equation, value, unit, description});
  }
  void note(const std::string& text) { out_.notes.push_back(text); }

 private:
  PushSupportPrediction& out_;
};

double contact_distance(const PushSupportInput& in) {
  return std::hypot(in.fixed_mm[0] - in.push_mm[0],
                    in.fixed_mm[1] - in.push_mm[1]);
}

void single_support(const PushSupportInput& in, Builder& b) {
  const SingleSupportInput& s = *in.single_support;
  const double theta = s.theta_deg / kDegPerRad;
  const double ksn = s.support_normal_n_per_mm,
               kst = s.support_tangent_n_per_mm;
  const double kdn = s.contact_normal_n_per_mm;
  const double crr = s.rolling_friction, cd = s.deformation_n_mm_per_rad;
  // The thesis leaves L of Eqs. 3.27-3.28 undefined; we take the lever of
  // the tangential push force about the support, L = |C1 C2|.
  const double l = contact_distance(in);
  const double series = ksn * kdn / (ksn + kdn);  // support and contact
  const double sp = in.distance_mm;
  b.add("single_support", "lever_mm", "3.27", l, "mm",
        "L = |C1 C2|, the lever of Eqs. 3.27 and 3.28");
  b.add("single_support", "push_force_normal_n", "3.23",
        -series * sp * std::sin(theta), "N",
        "f_p^n = -K_s^n K_d^n / (K_s^n + K_d^n) S_p sin(theta)");
  // As printed, 3.25 is C_rr times 3.23: C_rr is dimensionless here.
  b.add("single_support", "push_force_tangent_rolled_n", "3.25",
        -series * crr * sp * std::sin(theta), "N",
        "f_p^t = -K_s^n K_d^n / (K_s^n + K_d^n) C_rr S_p sin(theta), rolled");
  const double unrolled = kst * cd / (l * l * kst + cd);
  b.add("single_support", "push_force_tangent_unrolled_n", "3.27",
        -unrolled * sp * std::cos(theta), "N",
        "f_pt = -K_s^t C_d / (L^2 K_s^t + C_d) S_p cos(theta), unrolled");
  // The push angle at which the rolled and unrolled tangential forces are
  // equal (3.25 = 3.27).
  b.add("single_support", "critical_angle_deg", "3.28",
        std::atan((1.0 / kdn) * (kst / ksn) * (cd / crr) * (ksn + kdn) /
                  (l * l * kst + cd)) *
            kDegPerRad,
        "deg",
        "delta_c = atan(1/K_d^n K_s^t/K_s^n C_d/C_rr (K_s^n + K_d^n) / "
        "(L^2 K_s^t + C_d))");
}

// The hybrid support model at push angle alpha and distance S_p; returns
// delta (rad) of Eq. 3.49.
double hybrid(const PushSupportInput& in, Builder& b) {
  const double a1 = in.push_mm[0], b1 = in.push_mm[1];
  const double a2 = in.fixed_mm[0], b2 = in.fixed_mm[1];
  const double a3 = in.spring_mm[0];
  const double ks = in.spring_n_per_mm, k2 = in.fixed_y_n_per_mm;
  const double alpha = in.alpha_deg / kDegPerRad;
  const double sa = std::sin(alpha), ca = std::cos(alpha);
  const double sp = in.distance_mm;
  const double a12 = a1 - a2, b12 = b1 - b2, a32 = a3 - a2;
  const double l12 = contact_distance(in);
  // d: the push force's lever about the pivot C2 per unit force (the
  // denominator of 3.34).
  const double d = a12 * sa - b12 * ca;
  const double d_scale = std::fabs(a12) + std::fabs(b12);
  const bool d_zero = vanishes(d, d_scale);
  const bool a32_zero = vanishes(a32, std::fabs(a2) + std::fabs(a3));
  if (d_zero)
    b.note(
        "hybrid: the push line passes through the fixed support C2 "
        "((a1 - a2) sin(alpha) = (b1 - b2) cos(alpha)): f1/f3 (3.34) and "
        "delta per f3 (3.44) are undefined");
  if (a32_zero)
    b.note(
        "hybrid: a3 = a2, the spring support acts through the pivot: "
        "delta per force (3.44, 3.45) and f3 are undefined");

  b.add("hybrid", "contact_distance_mm", "3.48", l12, "mm",
        "|C1 C2| = sqrt((a2 - a1)^2 + (b2 - b1)^2)");
  std::optional<double> ratio;
  if (!d_zero) ratio = (a2 - a3) / d;
  b.add("hybrid", "f1_over_f3", "3.34", ratio, "1",
        "f1 / f3 = (a2 - a3) / (a1 sin a - b1 cos a - a2 sin a + b2 cos a)");

  const double delta = ca * sp / l12;
  b.add("hybrid", "delta_from_sp_deg", "3.49", delta * kDegPerRad, "deg",
        "delta = cos(alpha) / sqrt((a2 - a1)^2 + (b2 - b1)^2) S_p");
  b.add("hybrid", "direction_amplitude_deg", "3.49", sp / l12 * kDegPerRad,
        "deg", "A of delta(alpha) = A cos(alpha - phi): S_p / |C1 C2|");
  b.add("hybrid", "direction_phase_deg", "3.49", 0.0, "deg",
        "phi of delta(alpha) = A cos(alpha - phi): 0 (alpha from x_1)");

  // 3.44 with its 1/sin(alpha) multiplied out (the same value, defined at
  // alpha = 0): delta/f3 = -sin a / (K2 d) - (K2 - Ks) / (a32 K2 Ks).
  std::optional<double> per_f3, per_f1;
  if (!d_zero && !a32_zero)
    per_f3 = -sa / (k2 * d) - (k2 - ks) / (a32 * k2 * ks);
  if (!a32_zero)
    per_f1 = sa / (a32 * k2) + d * (k2 - ks) / (a32 * a32 * k2 * ks);
  b.add("hybrid", "delta_per_f3_deg_per_n", "3.44",
        per_f3 ? std::optional<double>(*per_f3 * kDegPerRad) : std::nullopt,
        "deg/N",
        "delta / f3 = sin a / ((a3 - a2) K2) [(a2 - a3) / ((a1 - a2) sin a - "
        "(b1 - b2) cos a) - (K2 - Ks) / (sin a Ks)]");
  b.add("hybrid", "delta_per_f1_deg_per_n", "3.45",
        per_f1 ? std::optional<double>(*per_f1 * kDegPerRad) : std::nullopt,
        "deg/N",
        "delta / f1 = sin a / ((a3 - a2) K2) + ((a1 - a2) sin a - (b1 - b2) "
        "cos a)(K2 - Ks) / ((a3 - a2)^2 K2 Ks)");

  // K_sys of 3.50 is derived as delta(3.49) / (delta/f1 of 3.45): the
  // printed 3.50 has (a12 cos a - b12 sin a) where 3.45 gives (a12 sin a -
  // b12 cos a); we keep the chain 3.45 + 3.49 self-consistent.
  const double k_den = l12 * (a32 * sa * ks + d * (k2 - ks));
  std::optional<double> k_sys, f1, f3;
  if (!vanishes(k_den, l12 * (std::fabs(a32) * ks + d_scale * (k2 + ks)))) {
    k_sys = a32 * a32 * ca * k2 * ks / k_den;
    f1 = *k_sys * sp;
    if (!a32_zero) f3 = *f1 * d / (a2 - a3);
  } else {
    b.note(
        "hybrid: a32 sin(alpha) Ks + ((a1 - a2) sin(alpha) - (b1 - b2) "
        "cos(alpha))(K2 - Ks) = 0: K_sys (3.50) is undefined");
  }
  b.add("hybrid", "k_sys_n_per_mm", "3.50", k_sys, "N/mm",
        "K_sys = a32^2 cos a K2 Ks / (|C1 C2| (a32 sin a Ks + (a12 sin a - "
        "b12 cos a)(K2 - Ks)))");
  b.add("hybrid", "f1_n", "3.51", f1, "N", "push force f1 = K_sys S_p");
  b.add("hybrid", "f3_n", "3.34", f3, "N",
        "spring support force f3 = f1 / (f1/f3)");
  std::optional<double> from_f3, from_f1, spring_disp, fixed_disp;
  if (per_f3 && f3) from_f3 = *per_f3 * *f3 * kDegPerRad;
  if (per_f1 && f1) from_f1 = *per_f1 * *f1 * kDegPerRad;
  if (f3) spring_disp = -*f3 / ks;
  if (f1 && f3) fixed_disp = -(sa * *f1 + *f3) / k2;
  b.add("hybrid", "delta_from_f3_deg", "3.44", from_f3, "deg",
        "delta = (delta/f3) f3");
  b.add("hybrid", "delta_from_f1_deg", "3.45", from_f1, "deg",
        "delta = (delta/f1) f1");
  b.add("hybrid", "spring_disp_y_mm", "3.35", spring_disp, "mm",
        "spring support displacement dS^y = -f3 / Ks");
  b.add("hybrid", "fixed_disp_y_mm", "3.41", fixed_disp, "mm",
        "fixed support compliance S_2^y = -(sin a f1 + f3) / K2");
  return delta;
}

void error_transfer(const PushSupportInput& in, Builder& b) {
  const ContactErrors& e = *in.errors;
  const double a2 = in.fixed_mm[0], b2 = in.fixed_mm[1];
  const double a3 = in.spring_mm[0], b3 = in.spring_mm[1];
  const double l12 = contact_distance(in);
  // sigma_1' = sigma_1 + sigma_1^T with sigma_1^T = sigma_2 = [0, s2y]
  // (3.59); the rotation that closes it about C2 (3.62). The square root
  // gives its size: the clockwise case of Fig. 3.8.
  const double sx = e.push_mm[0], sy = e.push_mm[1] + e.fixed_y_mm;
  const double rot = std::sqrt(sx * sx + sy * sy) / l12;
  b.add("error_transfer", "rotation_deg", "3.65", rot * kDegPerRad, "deg",
        "sqrt((s1x^2 + (s1y + s2y)^2) / ((a2 - a1)^2 + (b2 - b1)^2))");
  b.add("error_transfer", "spring_dx_mm", "3.65", (b2 - b3) * rot, "mm",
        "dS_C3 x = (b2 - b3) rotation");
  b.add("error_transfer", "spring_dy_mm", "3.65", -(a2 - a3) * rot, "mm",
        "dS_C3 y = -(a2 - a3) rotation");
  b.add("error_transfer", "object_dx_mm", "3.65", b2 * rot, "mm",
        "dS_O x = b2 rotation");
  b.add("error_transfer", "object_dy_mm", "3.65", -a2 * rot, "mm",
        "dS_O y = -a2 rotation");
  b.add("error_transfer", "translation_dy_mm", "3.58", e.fixed_y_mm, "mm",
        "dS_O^T y = s2y (the translation before the rotation)");
  // 3.65 as printed holds only the rotation's part; 3.57 adds the
  // translation of 3.58 (x component 0).
  b.add("error_transfer", "object_total_dx_mm", "3.57", b2 * rot, "mm",
        "dS_O^T + dS_O^TR, x");
  b.add("error_transfer", "object_total_dy_mm", "3.57", e.fixed_y_mm - a2 * rot,
        "mm", "dS_O^T + dS_O^TR, y");
}

void virtual_frame(const PushSupportInput& in, Builder& b) {
  const std::array<double, 2>* x[3] = {&in.push_mm, &in.fixed_mm,
                                       &in.spring_mm};
  for (int k = 0; k < 2; ++k) {
    const double c = ((*x[0])[k] + (*x[1])[k] + (*x[2])[k]) / 3.0;
    b.add("virtual_frame", k == 0 ? "centre_x_mm" : "centre_y_mm", "2.1", c,
          "mm", "x_o = (x_1 + x_2 + x_3) / 3");
  }
  if (!in.grasp_forces_n) {
    b.note("virtual_frame: no grasp_forces_n: Eq. 2.2 not evaluated");
    return;
  }
  const auto& f = *in.grasp_forces_n;
  const double total = f[0] + f[1] + f[2];
  for (int k = 0; k < 2; ++k) {
    const double c =
        (f[0] * (*x[0])[k] + f[1] * (*x[1])[k] + f[2] * (*x[2])[k]) / total;
    b.add("virtual_frame", k == 0 ? "weighted_x_mm" : "weighted_y_mm", "2.2", c,
          "mm", "x_o = sum(f_di x_i) / sum(f_di)");
  }
}

void enhanced(const PushSupportInput& in, double delta, Builder& b) {
  // S_O2: the object centre's motion as it turns by delta (3.49) about the
  // fixed support, [b2, -a2] delta (3.61).
  const double a2 = in.fixed_mm[0], b2 = in.fixed_mm[1];
  const double sx = b2 * delta, sy = -a2 * delta;
  const double alpha = in.alpha_deg / kDegPerRad;
  const double px = in.distance_mm * std::cos(alpha);
  const double py = in.distance_mm * std::sin(alpha);
  b.add("enhanced", "s_o2_x_mm", "3.61", sx, "mm", "S_O2 x = b2 delta");
  b.add("enhanced", "s_o2_y_mm", "3.61", sy, "mm", "S_O2 y = -a2 delta");
  b.add("enhanced", "fixed_motion_x_mm", "3.67", -sx, "mm", "P_2 = -S_O2, x");
  b.add("enhanced", "fixed_motion_y_mm", "3.67", -sy, "mm", "P_2 = -S_O2, y");
  b.add("enhanced", "push_x_mm", "3.68", px - sx, "mm",
        "P_1' = P_1 - S_O2, x (P_1 = S_p [cos a, sin a])");
  b.add("enhanced", "push_y_mm", "3.68", py - sy, "mm", "P_1' = P_1 - S_O2, y");
  b.add("enhanced", "push_length_mm", "3.68", std::hypot(px - sx, py - sy),
        "mm", "|P_1'|");
  b.add("enhanced", "push_angle_deg", "3.68",
        std::atan2(py - sy, px - sx) * kDegPerRad, "deg",
        "direction of P_1' to x_1");
  std::optional<double> fraction;
  if (in.distance_mm > 0) fraction = std::hypot(sx, sy) / in.distance_mm;
  b.add("enhanced", "correction_fraction", "3.67", fraction, "1",
        "|S_O2| / S_p (the thesis: about 0.1)");
}

}  // namespace

const ModelQuantity* PushSupportPrediction::find(
    const std::string& model, const std::string& name) const {
  for (const ModelQuantity& q : quantities)
    if (q.model == model && q.name == name) return &q;
  return nullptr;
}

PushSupportPrediction predict_push_support(const PushSupportInput& in) {
  PushSupportPrediction out;
  Builder b(out);
  if (in.single_support) {
    single_support(in, b);
  } else {
    b.note(
        "single_support: no single_support section: Eqs. 3.23-3.28 not "
        "evaluated");
  }
  const double delta = hybrid(in, b);
  if (in.errors) {
    error_transfer(in, b);
  } else {
    b.note(
        "error_transfer: no contact_errors section: Eq. 3.65 not "
        "evaluated");
  }
  virtual_frame(in, b);
  enhanced(in, delta, b);
  return out;
}

DirectionPrediction hybrid_direction_law(const PushSupportInput& in,
                                         double distance_mm) {
  DirectionPrediction p;
  p.contact_distance_mm = contact_distance(in);
  p.amplitude_deg = distance_mm / p.contact_distance_mm * kDegPerRad;
  p.phase_deg = 0;
  return p;
}

}  // namespace pushlab
