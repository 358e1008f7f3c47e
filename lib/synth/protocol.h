#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace pushlab {

// One planned action pair of a generated experiment.
struct PlannedPush {
  double theta_deg = 0;
  double alpha_deg = 0;
  double distance_mm = 0;
  int sequence = 0;
  int repeat = 0;
  std::string label;
  bool disturbed = false;  // a poke during this push (robustness)
};

// The protocol of one thesis experiment (chapter 4 / section 5.2.2): which
// pushes, in which order, and the roles of the fingers.
struct Protocol {
  std::string experiment;
  std::string manipulation;   // yaw | pitch
  std::string support_model;  // single | hybrid | enhanced | virtual-frame
  std::string push_finger;    // th (pitch) | ff (yaw)
  std::string fixed_finger;   // the fixed support finger
  std::string spring_finger;  // empty for the single support model
  std::vector<double> expected_axis;
  std::vector<PlannedPush> pushes;
  // A grasp disturbance with no push (robustness, Figs. 4.36-4.37): seconds
  // after the end of the last push of sequence 0, or none.
  bool grasp_poke = false;
};

// `manipulation` may be empty (the experiment's default, as in the thesis).
// Throws SettingError for an unknown experiment or manipulation.
Protocol make_protocol(const std::string& experiment,
                       const std::string& manipulation);
// Keeps only the first `max_pushes` pushes (0 keeps all): short test sessions.
void truncate_protocol(Protocol& protocol, int max_pushes);

}  // namespace pushlab
