#pragma once

#include <Eigen/Core>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "pushlab/synth/biotac_model.h"
#include "pushlab/synth/motion_model.h"
#include "pushlab/synth/protocol.h"

namespace pushlab {

// One action pair placed on the session clock.
struct ScheduledPush {
  long long push_id = 0;
  double t_start = 0;
  double t_end = 0;  // end of its action pair (window end + settling)
  PlannedPush plan;
  PushOutcome outcome;
  Pchip push_curve;
  // Object pose before the push (object frame in the camera frame).
  Eigen::Matrix3d rotation_before = Eigen::Matrix3d::Identity();
  Eigen::Vector3d position_before_m = Eigen::Vector3d::Zero();
  // Zeroed PDC left on each finger by earlier slips of the same grasp.
  double slip_offset_push = 0;
  // The same after its action pair (what a slip left).
  Eigen::Matrix3d rotation_after = Eigen::Matrix3d::Identity();
  Eigen::Vector3d position_after_m = Eigen::Vector3d::Zero();
  double slip_offset_after = 0;
};

// A human poke on the object (section 4.7): short, negative yaw.
struct Poke {
  double t = 0;
  bool during_grasp = false;  // Figs. 4.36-4.37 (no push) or 4.38-4.39
};

// The whole noise-free session: where the object is and what each BioTac
// reads at any instant on the session clock.
class Timeline {
 public:
  Timeline(const Protocol& protocol, double duration_scale, double variation,
           std::mt19937_64& rng);

  double duration() const { return duration_; }
  double duration_scale() const { return scale_; }
  const Protocol& protocol() const { return protocol_; }
  const std::vector<ScheduledPush>& pushes() const { return pushes_; }
  const std::vector<Poke>& pokes() const { return pokes_; }

  // Object frame in the camera frame at time t.
  void object_pose(double t, Eigen::Matrix3d& rotation,
                   Eigen::Vector3d& position_m) const;
  // Raw PDC (counts, with each finger's offset and slow drift) at time t.
  double pdc(const std::string& finger, double t) const;
  // Where the push finger tip is along the push, 0..1 (for the renderer).
  double push_progress(double t) const;

 private:
  int push_at(double t) const;  // index of the push whose pair holds t, or -1
  // The last push that ended at or before t within the current grasp, or -1.
  int last_push_of_grasp(double t) const;
  int grasp_at(double t) const;
  double zeroed_push_pdc(double t) const;
  double spring_pdc(double t) const;
  double poke_pdc(const std::string& finger, double t) const;
  Eigen::Vector3d poke_rotation(double t) const;

  Protocol protocol_;
  double scale_ = 1;
  double duration_ = 0;
  std::vector<ScheduledPush> pushes_;
  std::vector<Poke> pokes_;
  // Per sequence: resting pose after the grasp, and when the grasp starts.
  struct Grasp {
    double t_begin = 0;
    double t_end = 0;
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  };
  std::vector<Grasp> grasps_;
  struct Drift {
    double offset, a1, p1, f1, a2, p2, f2, rate;
  };
  std::map<std::string, Drift> drift_;
};

// Rotation matrix of a rotation vector (rad) and back.
Eigen::Matrix3d rotation_from_vector(const Eigen::Vector3d& v);
Eigen::Vector3d vector_from_rotation(const Eigen::Matrix3d& r);

}  // namespace pushlab
