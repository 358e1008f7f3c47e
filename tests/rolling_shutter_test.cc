// lib/track/rolling_shutter: the tag's image velocity from its neighbours
// and the pose moved by sensitivity x velocity x line delay, against values
// worked out by hand.
#include "pushlab/track/rolling_shutter.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace pushlab {
namespace {

// The tag centre at (x, 0, 1) m, frame times 0.1 s apart.
TrackedFrame at(double t, double x) {
  TrackedFrame f;
  f.t = t;
  f.detected = true;
  f.position_m = Eigen::Vector3d(x, 0, 1);
  return f;
}

TEST(RollingShutter, VelocityFromTheNeighboursOnly) {
  std::vector<TrackedFrame> frames = {at(0, 0), at(0.1, 0.01), at(0.2, 0.03),
                                      at(0.3, 0.03), at(1.0, 0.5)};
  // Central: (0.03 - 0) / 0.2; one-sided at the ends and before the gap.
  EXPECT_NEAR(tag_image_velocity(frames, 1, Eigen::Vector3d::Zero(), 0.2)->x(),
              0.15, 1e-12);
  EXPECT_NEAR(tag_image_velocity(frames, 0, Eigen::Vector3d::Zero(), 0.2)->x(),
              0.1, 1e-12);
  EXPECT_NEAR(tag_image_velocity(frames, 3, Eigen::Vector3d::Zero(), 0.2)->x(),
              0.0, 1e-12);
  EXPECT_FALSE(tag_image_velocity(frames, 4, Eigen::Vector3d::Zero(), 0.2));
  frames[2].detected = false;
  EXPECT_NEAR(tag_image_velocity(frames, 1, Eigen::Vector3d::Zero(), 0.2)->x(),
              0.1, 1e-12);
}

TEST(RollingShutter, PoseMovesBySensitivityTimesShift) {
  std::vector<TrackedFrame> frames = {at(0, 0), at(0.1, 0.02), at(0.2, 0.04)};
  // d omega_z / d s_x = 100, d t_y / d s_x = -2 (made up).
  Eigen::Matrix<double, 6, 2> g = Eigen::Matrix<double, 6, 2>::Zero();
  g(2, 0) = 100;
  g(4, 0) = -2;
  ShearCorrection correction;
  correction.sensitivity = g;
  const std::vector<std::optional<ShearCorrection>> sensitivity = {
      std::nullopt, correction, std::nullopt};
  const double delay = 5e-5;
  EXPECT_EQ(correct_rolling_shutter(frames, sensitivity,
                                    Eigen::Vector3d::Zero(), delay, 0.2),
            1);
  // Velocity 0.2 /s: shift s_x = 1e-5, omega_z = 1e-3 rad, t_y = -2e-5 m.
  EXPECT_NEAR(Eigen::AngleAxisd(frames[1].rotation).angle(), 1e-3, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(frames[1].rotation).axis().z(), 1, 1e-9);
  EXPECT_NEAR(frames[1].position_m.y(), -2e-5, 1e-15);
  EXPECT_NEAR(frames[1].position_m.x(), 0.02, 1e-15);
  EXPECT_TRUE(frames[0].rotation.isIdentity());
  EXPECT_EQ(frames[2].position_m, Eigen::Vector3d(0.04, 0, 1));
  // The object offset turns with the rotation: the object point 0.1 m along
  // x of the tag centre swings by omega_z x 0.1 m along y.
  std::vector<TrackedFrame> offset = {at(0, 0.1), at(0.1, 0.12), at(0.2, 0.14)};
  correct_rolling_shutter(offset, sensitivity, Eigen::Vector3d(0.1, 0, 0),
                          delay, 0.2);
  EXPECT_NEAR(offset[1].position_m.y(), -2e-5 + 1e-4, 1e-9);
  // A refinement that modelled a shear of 0.4e-5 about the tag's centre row
  // is moved by the rest, G (1e-5 - 0.4e-5), and its offset (t_x 3e-6
  // here); without a velocity (a lone frame) by its offset alone.
  ShearCorrection modelled = correction;
  modelled.applied = {0.4e-5, 0};
  modelled.offset << 0, 0, 0, 3e-6, 0, 0;
  std::vector<TrackedFrame> part = {at(0, 0), at(0.1, 0.02), at(0.2, 0.04),
                                    at(5, 0.5)};
  correct_rolling_shutter(part,
                          {std::nullopt, modelled, std::nullopt, modelled},
                          Eigen::Vector3d::Zero(), delay, 0.2);
  EXPECT_NEAR(Eigen::AngleAxisd(part[1].rotation).angle(), 6e-4, 1e-12);
  EXPECT_NEAR(part[1].position_m.y(), -1.2e-5, 1e-15);
  EXPECT_NEAR(part[1].position_m.x(), 0.02 + 3e-6, 1e-15);
  EXPECT_NEAR(Eigen::AngleAxisd(part[3].rotation).angle(), 0, 1e-15);
  EXPECT_NEAR(part[3].position_m.x(), 0.5 + 3e-6, 1e-15);
}

}  // namespace
}  // namespace pushlab
