#include "pushlab/track/rolling_shutter.h"

#include <Eigen/Geometry>
#include <cmath>

namespace pushlab {
namespace {

// The tag centre's ray (x/z, y/z) of a tracked frame.
Eigen::Vector2d centre_ray(const TrackedFrame& f,
                           const Eigen::Vector3d& offset) {
  const Eigen::Vector3d c = f.position_m - f.rotation * offset;
  return {c.x() / c.z(), c.y() / c.z()};
}

}  // namespace

std::optional<Eigen::Vector2d> tag_image_velocity(
    const std::vector<TrackedFrame>& frames, size_t i,
    const Eigen::Vector3d& object_offset_m, double max_gap_s) {
  const TrackedFrame& f = frames[i];
  const auto neighbour = [&](long j) -> const TrackedFrame* {
    if (j < 0 || j >= static_cast<long>(frames.size())) return nullptr;
    const TrackedFrame& n = frames[static_cast<size_t>(j)];
    if (!n.detected || !(std::abs(n.t - f.t) <= max_gap_s) || n.t == f.t) {
      return nullptr;
    }
    return &n;
  };
  const long k = static_cast<long>(i);
  const TrackedFrame* before = neighbour(k - 1);
  const TrackedFrame* after = neighbour(k + 1);
  if (before == nullptr && after == nullptr) return std::nullopt;
  const TrackedFrame& a = before != nullptr ? *before : f;
  const TrackedFrame& b = after != nullptr ? *after : f;
  return (centre_ray(b, object_offset_m) - centre_ray(a, object_offset_m)) /
         (b.t - a.t);
}

Eigen::Vector2d frame_shear(const std::vector<TrackedFrame>& frames, size_t i,
                            const ShearCorrection& correction,
                            const Eigen::Vector3d& object_offset_m,
                            double line_delay_s, double max_gap_s) {
  const std::optional<Eigen::Vector2d> v =
      tag_image_velocity(frames, i, object_offset_m, max_gap_s);
  return v ? Eigen::Vector2d(*v * line_delay_s) : correction.applied;
}

bool move_to_principal_row(Eigen::Matrix3d& rotation,
                           Eigen::Vector3d& position_m,
                           const Eigen::Matrix<double, 6, 1>& d,
                           const Eigen::Vector3d& object_offset_m) {
  if (!d.allFinite()) return false;
  const Eigen::Vector3d centre = position_m - rotation * object_offset_m;
  const Eigen::Vector3d omega = d.head<3>();
  if (omega.norm() > 0) {
    rotation =
        rotation *
        Eigen::AngleAxisd(omega.norm(), omega.normalized()).toRotationMatrix();
  }
  position_m = centre + d.tail<3>() + rotation * object_offset_m;
  return true;
}

long correct_rolling_shutter(
    std::vector<TrackedFrame>& frames,
    const std::vector<std::optional<ShearCorrection>>& corrections,
    const Eigen::Vector3d& object_offset_m, double line_delay_s,
    double max_gap_s) {
  if (!(line_delay_s != 0)) return 0;
  // Every frame's shear before any frame moves.
  std::vector<std::optional<Eigen::Vector2d>> shear(frames.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].detected && i < corrections.size() && corrections[i]) {
      shear[i] = frame_shear(frames, i, *corrections[i], object_offset_m,
                             line_delay_s, max_gap_s);
    }
  }
  long moved = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    if (!shear[i]) continue;
    TrackedFrame& f = frames[i];
    moved += move_to_principal_row(f.rotation, f.position_m,
                                   corrections[i]->change(*shear[i]),
                                   object_offset_m);
  }
  return moved;
}

}  // namespace pushlab
