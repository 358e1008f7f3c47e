#pragma once
// One generated session of every experiment type of docs/session-format.md at
// the thesis geometry (pushlab synth defaults: 640x480, 40 mm tag ~24 cm
// away), with the forms a lab may record (distortion, AVI, image frames
// with irregular times, ROS layouts), made once and shared by the
// detection tests and the extract+check tests.
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "test_support.h"

namespace pushlab::test {

struct SessionCase {
  std::string experiment;
  std::string extra;
};

inline const std::vector<SessionCase>& every_experiment() {
  static const std::vector<SessionCase> cases{
      {"repeatability", ""},
      {"multi-distance", ""},
      {"multi-direction", "--manipulation pitch"},
      {"density", "--distortion on"},
      {"hybrid-direction", "--distortion off"},
      {"hybrid-distance", "--video avi"},
      {"robustness", ""},
      {"enhanced", "--video frames --timestamps irregular"},
      {"virtual-frame", "--camera-form ros --biotac-form ros"},
      {"other", ""},
  };
  return cases;
}

// The thesis's timing (duration scale 1, where pk1..pk3 are as precise as
// the targets ask), three pushes at 10 fps, three times the usual finger
// occlusions. Detection and extract+check tests share each session (the
// first test to ask generates it, the others wait for it).
inline std::filesystem::path experiment_session(const SessionCase& c) {
  const std::string args = c.experiment + " " + c.extra +
                           " --pushes 3 --fps 10 --occlusion 3 --seed 200";
  return generated_session("session-" + c.experiment, args);
}

// gtest parameter names: the experiment, '-' as '_'.
inline std::string case_name(const SessionCase& c) {
  std::string name = c.experiment;
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

inline void PrintTo(const SessionCase& c, std::ostream* os) {
  *os << c.experiment << " " << c.extra;
}

}  // namespace pushlab::test
