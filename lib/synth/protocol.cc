#include "pushlab/synth/protocol.h"

#include <fmt/format.h>

#include <stdexcept>

#include "pushlab/io/input_error.h"

namespace pushlab {
namespace {

std::vector<double> range(double from, double to, double step) {
  std::vector<double> values;
  for (double v = from; v <= to + 1e-9; v += step) values.push_back(v);
  return values;
}

void set_roles(Protocol& p) {
  if (p.manipulation == "pitch") {
    // Section 4.2.3: thumb pushes, index and ring fingers hold (single
    // support).
    p.push_finger = "th";
    p.fixed_finger = "ff";
    p.spring_finger = "";
    p.expected_axis = {0, -1, 0};
    if (p.support_model.empty()) p.support_model = "single";
  } else {
    // Index pushes, thumb is the fixed support, ring the spring support.
    p.push_finger = "ff";
    p.fixed_finger = "th";
    p.spring_finger = "rf";
    p.expected_axis = {0, 0, -1};
    if (p.support_model.empty()) p.support_model = "hybrid";
  }
}

void add(Protocol& p, double theta, double alpha, double distance,
         int sequence = 0, int repeat = 0, const std::string& label = "") {
  PlannedPush push;
  push.theta_deg = theta;
  push.alpha_deg = alpha;
  push.distance_mm = distance;
  push.sequence = sequence;
  push.repeat = repeat;
  push.label = label;
  p.pushes.push_back(push);
}

}  // namespace

Protocol make_protocol(const std::string& experiment,
                       const std::string& manipulation_arg) {
  Protocol p;
  p.experiment = experiment;
  const std::string& m = manipulation_arg;
  if (!m.empty() && m != "yaw" && m != "pitch") {
    throw SettingError::of("manipulation",
                           fmt::format("expected yaw or pitch, got '{}'", m));
  }
  if (experiment == "repeatability") {
    // Section 4.3: 10 pushes per direction, 2 s wait after each.
    p.manipulation = m.empty() ? "yaw" : m;
    set_roles(p);
    const std::vector<std::array<double, 3>> dirs =
        p.manipulation == "pitch"
            ? std::vector<std::array<double, 3>>{{90, -15, 4},
                                                 {90, 0, 8},
                                                 {90, -30, 8}}
            : std::vector<std::array<double, 3>>{
                  {-15, 0, 8}, {-30, 0, 4}, {-30, -30, 4}};
    for (const auto& d : dirs) {
      for (int r = 0; r < 10; ++r) add(p, d[0], d[1], d[2], 0, r);
    }
  } else if (experiment == "multi-distance") {
    // Section 4.4: P_d = (0, 0), P_l = 4..10 mm once each, 3 sequences.
    p.manipulation = m.empty() ? "yaw" : m;
    set_roles(p);
    const double theta = p.manipulation == "pitch" ? 90 : 0;
    for (int s = 0; s < 3; ++s) {
      for (double d : range(4, 10, 1)) add(p, theta, 0, d, s);
    }
  } else if (experiment == "multi-direction") {
    p.manipulation = m.empty() ? "yaw" : m;
    set_roles(p);
    if (p.manipulation == "pitch") {
      // Section 4.5: from (60, 15) to (120, -60), P_l = 4 mm, 30 pushes.
      for (double theta : range(60, 120, 15)) {
        for (double alpha = 15; alpha >= -60 - 1e-9; alpha -= 15) {
          add(p, theta, alpha, 4);
        }
      }
    } else {
      // From (-60, -60) to (60, 30), P_l = 8 mm, 63 pushes.
      for (double theta : range(-60, 60, 15)) {
        for (double alpha : range(-60, 30, 15)) add(p, theta, alpha, 8);
      }
    }
  } else if (experiment == "density") {
    // Section 5.2.2, Algorithm 1: P_l 2..10, theta and alpha -60..60 by 15.
    p.manipulation = m.empty() ? "yaw" : m;
    set_roles(p);
    for (double d : range(2, 10, 1)) {
      for (double theta : range(-60, 60, 15)) {
        for (double alpha : range(-60, 60, 15)) add(p, theta, alpha, d);
      }
    }
  } else if (experiment == "hybrid-direction") {
    // Section 4.6.1: P_d = (-30, alpha), alpha -60..60 by 15, P_l = 8 mm,
    // the nine pushes conducted three times (three grasps).
    p.manipulation = m.empty() ? "yaw" : m;
    set_roles(p);
    for (int s = 0; s < 3; ++s) {
      for (double alpha : range(-60, 60, 15)) add(p, -30, alpha, 8, s);
    }
  } else if (experiment == "hybrid-distance") {
    // Section 4.6.2: P_d = (-30, 15), P_l 4..10 mm, each three times.
    p.manipulation = m.empty() ? "yaw" : m;
    set_roles(p);
    for (double d : range(4, 10, 1)) {
      for (int r = 0; r < 3; ++r) add(p, -30, 15, d, 0, r);
    }
  } else if (experiment == "robustness") {
    // Section 4.7: a grasp disturbance, then manipulations at (-30, 15),
    // 8 mm, one of them poked at 3 s (Figs. 4.38-4.39).
    p.manipulation = m.empty() ? "yaw" : m;
    set_roles(p);
    for (int r = 0; r < 5; ++r) {
      add(p, -30, 15, 8, 0, r, r == 2 ? "disturbed" : "");
      p.pushes.back().disturbed = (r == 2);
    }
    p.grasp_poke = true;
  } else if (experiment == "enhanced" || experiment == "virtual-frame") {
    // Sections 4.8-4.9: rotate as far as the hand allows in growing steps;
    // the comparison reads max rotation and the position error there.
    p.manipulation = m.empty() ? "yaw" : m;
    set_roles(p);
    p.support_model = experiment;
    for (int s = 0; s < 2; ++s) {
      for (double d : range(2, 16, 2)) add(p, -30, 15, d, s);
    }
  } else if (experiment == "other") {
    p.manipulation = m.empty() ? "yaw" : m;
    set_roles(p);
    const double theta0 = p.manipulation == "pitch" ? 90 : -30;
    for (double dt : {-15.0, 0.0, 15.0}) {
      for (double alpha : {-15.0, 0.0, 15.0}) add(p, theta0 + dt, alpha, 6);
    }
  } else {
    throw SettingError::of(
        "experiment",
        fmt::format(
            "unknown experiment '{}': expected repeatability, multi-distance, "
            "multi-direction, density, hybrid-direction, hybrid-distance, "
            "robustness, enhanced, virtual-frame or other",
            experiment));
  }
  return p;
}

void truncate_protocol(Protocol& protocol, int max_pushes) {
  if (max_pushes > 0 &&
      protocol.pushes.size() > static_cast<size_t>(max_pushes)) {
    protocol.pushes.resize(static_cast<size_t>(max_pushes));
  }
}

}  // namespace pushlab
