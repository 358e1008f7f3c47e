#pragma once
// One generated session of every experiment type of session-format.md at
// the thesis geometry (pushlab synth defaults: 640x480, 40 mm tag ~24 cm
// away), with the forms a lab may record (distortion, AVI, image frames
// with irregular times, ROS layouts, 720p), made once and shared by the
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
  int pushes = 4;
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
      {"other", "--resolution 1280x720", 3},
  };
  return cases;
}

// Short action pairs (duration scale 0.2) at 10 fps, three times the usual
// finger occlusions.
inline std::filesystem::path experiment_session(const SessionCase& c) {
  const std::string args = c.experiment + " " + c.extra + " --pushes " +
                           std::to_string(c.pushes) +
                           " --duration-scale 0.2 --fps 10 --occlusion 3"
                           " --seed 100";
  return generated_session("detect-" + c.experiment, args);
}

// The same forms at the thesis's timing (duration scale 1, where pk1..pk3
// are as precise as the targets ask) and geometry (640x480 for every case),
// three pushes at 10 fps: the extract+check sessions.
inline std::filesystem::path thesis_session(const SessionCase& c) {
  const std::string extra =
      c.extra.find("--resolution") == std::string::npos ? c.extra : "";
  const std::string args = c.experiment + " " + extra +
                           " --pushes 3 --fps 10 --occlusion 3 --seed 200";
  return generated_session("thesis-" + c.experiment, args);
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
