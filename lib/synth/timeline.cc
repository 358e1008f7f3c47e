#include "pushlab/synth/timeline.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "pushlab/stats/angles.h"

namespace pushlab {
namespace {

constexpr double kLeadIn = 2.0;      // s of rest before the first push
constexpr double kSettle = 1.5;      // s after each window before the next push
constexpr double kRegrasp = 3.0;     // s between sequences (release, grasp)
constexpr double kTail = 2.0;        // s of rest after the last push
constexpr double kPokeLength = 0.5;  // s

// A smooth 0 -> 1 -> 0 pulse over [0, 1].
double pulse(double tau) {
  if (tau <= 0 || tau >= 1) return 0;
  const double s = std::sin(M_PI * tau);
  return s * s;
}

}  // namespace

Eigen::Matrix3d rotation_from_vector(const Eigen::Vector3d& v) {
  const double angle = v.norm();
  if (angle < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

Eigen::Vector3d vector_from_rotation(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.axis() * aa.angle();
}

Timeline::Timeline(const Protocol& protocol, double duration_scale,
                   double variation, std::mt19937_64& rng)
    : protocol_(protocol), scale_(duration_scale) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);

  // Resting pose of a grasp: the box rests a few degrees tilted, ~24 cm above
  // the camera (object centre 2 cm further, inside the box).
  auto draw_grasp = [&](double t_begin) {
    Grasp g;
    g.t_begin = t_begin;
    const Eigen::Vector3d tilt(2.5 + 1.0 * normal(rng),
                               -2.0 + 1.0 * normal(rng),
                               12.0 + 4.0 * normal(rng));
    g.rotation = rotation_from_vector(tilt * kRadPerDeg);
    g.position_m = Eigen::Vector3d(0.004 + 0.002 * normal(rng),
                                   -0.003 + 0.002 * normal(rng),
                                   0.26 + 0.003 * normal(rng));
    return g;
  };

  const double pair = 7.0 * scale_ + kSettle;
  double t = kLeadIn;
  if (protocol_.grasp_poke) {
    pokes_.push_back({t, true});
    t += 4.0;
  }
  grasps_.push_back(draw_grasp(0.0));
  int sequence = protocol_.pushes.empty() ? 0 : protocol_.pushes[0].sequence;
  Eigen::Matrix3d rotation = grasps_.back().rotation;
  Eigen::Vector3d position = grasps_.back().position_m;
  double slip_offset = 0;
  long long id = 0;
  for (const PlannedPush& plan : protocol_.pushes) {
    if (plan.sequence != sequence) {
      grasps_.back().t_end = t;
      t += kRegrasp;
      grasps_.push_back(draw_grasp(t));
      rotation = grasps_.back().rotation;
      position = grasps_.back().position_m;
      slip_offset = 0;
      sequence = plan.sequence;
    }
    ScheduledPush push;
    push.push_id = id++;
    push.t_start = t;
    push.t_end = t + pair;
    push.plan = plan;
    push.outcome = draw_push_outcome(protocol_, plan, variation, rng);
    // A shortened pair is the same push played faster: the PDC curve keeps
    // its shape and its rates (pk1..pk3 follow the laws at any scale), so
    // its values (the residual pk4, slips, the valley) shrink with the scale.
    PushOutcome scaled = push.outcome;
    scaled.pk1 *= scale_;
    scaled.pk2 *= scale_;
    scaled.pk4 *= scale_;
    scaled.valley *= scale_;
    push.push_curve = push_finger_curve(scaled);
    push.rotation_before = rotation;
    push.position_before_m = position;
    push.slip_offset_push = slip_offset;
    if (plan.disturbed) pokes_.push_back({t + 3.0 * scale_, false});
    // A slip leaves the object turned and the contact pressed differently.
    rotation = rotation * rotation_from_vector(push.outcome.residual_rotation);
    position +=
        push.rotation_before * (push.outcome.residual_translation_mm / 1000.0);
    if (push.outcome.slip) slip_offset += scaled.pk4;
    push.rotation_after = rotation;
    push.position_after_m = position;
    push.slip_offset_after = slip_offset;
    pushes_.push_back(std::move(push));
    t += pair;
  }
  grasps_.back().t_end = t;
  duration_ = t + kTail;

  // Each finger: a raw offset (PDC counts are absolute) and slow drift.
  const std::map<std::string, double> offsets{
      {"th", 2011}, {"ff", 1874}, {"mf", 1950}, {"rf", 1902}, {"lf", 1988}};
  for (const auto& [finger, offset] : offsets) {
    Drift d;
    d.offset = offset + std::round(20 * normal(rng));
    d.a1 = 1.5 + uniform(rng);
    d.p1 = 150 + 200 * uniform(rng);
    d.f1 = 2 * M_PI * uniform(rng);
    d.a2 = 0.5 + 0.5 * uniform(rng);
    d.p2 = 40 + 40 * uniform(rng);
    d.f2 = 2 * M_PI * uniform(rng);
    d.rate = 0.004 * normal(rng);
    drift_[finger] = d;
  }
}

int Timeline::push_at(double t) const {
  auto it = std::upper_bound(
      pushes_.begin(), pushes_.end(), t,
      [](double value, const ScheduledPush& p) { return value < p.t_start; });
  if (it == pushes_.begin()) return -1;
  --it;
  return t < it->t_end ? static_cast<int>(it - pushes_.begin()) : -1;
}

int Timeline::grasp_at(double t) const {
  int g = 0;
  while (g + 1 < static_cast<int>(grasps_.size()) &&
         t >= grasps_[g + 1].t_begin)
    ++g;
  return g;
}

int Timeline::last_push_of_grasp(double t) const {
  int idx = static_cast<int>(
                std::upper_bound(pushes_.begin(), pushes_.end(), t,
                                 [](double value, const ScheduledPush& p) {
                                   return value < p.t_start;
                                 }) -
                pushes_.begin()) -
            1;
  if (idx >= 0 && pushes_[idx].t_end > t) --idx;  // t inside this pair
  if (idx < 0) return -1;
  return pushes_[idx].t_start >= grasps_[grasp_at(t)].t_begin ? idx : -1;
}

void Timeline::object_pose(double t, Eigen::Matrix3d& rotation,
                           Eigen::Vector3d& position_m) const {
  // Between grasps the object is carried to its next resting pose.
  for (size_t g = 0; g + 1 < grasps_.size(); ++g) {
    if (t >= grasps_[g].t_end && t < grasps_[g + 1].t_begin) {
      const double f = minimum_jerk(
          (t - grasps_[g].t_end) / (grasps_[g + 1].t_begin - grasps_[g].t_end));
      Eigen::Matrix3d end_rotation;
      Eigen::Vector3d end_position;
      object_pose(grasps_[g].t_end - 1e-9, end_rotation, end_position);
      const Eigen::Quaterniond q0(end_rotation), q1(grasps_[g + 1].rotation);
      rotation = q0.slerp(f, q1).toRotationMatrix();
      position_m = (1 - f) * end_position + f * grasps_[g + 1].position_m;
      return;
    }
  }
  const int k = push_at(t);
  if (k < 0) {
    // At rest: the pose left by the grasp's last push, or the grasp's own.
    const int last = last_push_of_grasp(t);
    if (last >= 0) {
      rotation = pushes_[last].rotation_after;
      position_m = pushes_[last].position_after_m;
    } else {
      rotation = grasps_[grasp_at(t)].rotation;
      position_m = grasps_[grasp_at(t)].position_m;
    }
  } else {
    const ScheduledPush& p = pushes_[k];
    const double u = (t - p.t_start) / scale_;
    double forward, back_done;
    if (u <= 3.0) {
      forward = minimum_jerk(u / 3.0);
      back_done = 0;
    } else {
      forward = 1.0 - minimum_jerk((u - 3.0) / 3.0);
      back_done = minimum_jerk((u - 3.0) / 3.0);
    }
    const Eigen::Vector3d v = p.outcome.rotation_vector * forward +
                              p.outcome.residual_rotation * back_done;
    const Eigen::Vector3d d_mm = p.outcome.translation_mm * forward +
                                 p.outcome.residual_translation_mm * back_done;
    rotation = p.rotation_before * rotation_from_vector(v);
    position_m = p.position_before_m + p.rotation_before * (d_mm / 1000.0);
  }
  const Eigen::Vector3d poke = poke_rotation(t);
  if (poke.squaredNorm() > 0) rotation = rotation * rotation_from_vector(poke);
}

Eigen::Vector3d Timeline::poke_rotation(double t) const {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (const Poke& poke : pokes_) {
    // A quick negative yaw, back within half a second (Figs. 4.37, 4.39).
    v.z() += 3.0 * kRadPerDeg * pulse((t - poke.t) / kPokeLength);
  }
  return v;
}

double Timeline::zeroed_push_pdc(double t) const {
  const int k = push_at(t);
  if (k >= 0) {
    const ScheduledPush& p = pushes_[k];
    const double u = (t - p.t_start) / scale_;
    double value = p.push_curve(u);
    // Without a slip the contact relaxes back after the move back.
    const double t7 = p.t_start + 7.0 * scale_;
    if (!p.outcome.slip && t > t7) value *= std::exp(-(t - t7) / 0.25);
    return p.slip_offset_push + value;
  }
  // At rest: what earlier slips of the current grasp left.
  const int last = last_push_of_grasp(t);
  return last >= 0 ? pushes_[last].slip_offset_after : 0.0;
}

double Timeline::spring_pdc(double t) const {
  const int k = push_at(t);
  if (k < 0) return 0;
  const ScheduledPush& p = pushes_[k];
  const double u = (t - p.t_start) / scale_;
  const double s =
      u <= 3.0 ? minimum_jerk(u / 3.0) : 1.0 - minimum_jerk((u - 3.0) / 3.0);
  return p.outcome.spring_pdc * s;
}

double Timeline::poke_pdc(const std::string& finger, double t) const {
  double value = 0;
  for (const Poke& poke : pokes_) {
    const double tau = (t - poke.t) / kPokeLength;
    if (tau <= 0 || tau >= 2) continue;
    // Fig. 4.36: the thumb rises then drops as the spring finger gives way,
    // the index loses contact, the ring rises then comes back.
    const double up = pulse(tau), late = pulse(tau - 0.6);
    if (finger == "th") value += 30 * up - 12 * late;
    if (finger == "ff") value += -45 * pulse(tau / 1.6);
    if (finger == "rf") value += 25 * up - 5 * late;
  }
  return value;
}

double Timeline::pdc(const std::string& finger, double t) const {
  const Drift& d = drift_.at(finger);
  double value = d.offset + d.a1 * std::sin(2 * M_PI * t / d.p1 + d.f1) +
                 d.a2 * std::sin(2 * M_PI * t / d.p2 + d.f2) + d.rate * t;
  const double push = zeroed_push_pdc(t);
  const double spring = protocol_.spring_finger.empty() ? 0.0 : spring_pdc(t);
  if (finger == protocol_.push_finger) {
    value += push;
  } else if (!protocol_.spring_finger.empty()) {
    // Hybrid support: the fixed thumb balances index and ring (Fig. 4.31).
    if (finger == protocol_.fixed_finger) value += push + spring;
    if (finger == protocol_.spring_finger) value += spring;
  } else {
    // Single support: the two fixed fingers share the thumb's push.
    if (finger == "ff") value += 0.55 * push;
    if (finger == "rf") value += 0.45 * push;
  }
  return value + poke_pdc(finger, t);
}

double Timeline::push_progress(double t) const {
  const int k = push_at(t);
  if (k < 0) return 0;
  const double u = (t - pushes_[k].t_start) / scale_;
  return u <= 3.0 ? minimum_jerk(u / 3.0) : 1.0 - minimum_jerk((u - 3.0) / 3.0);
}

}  // namespace pushlab
