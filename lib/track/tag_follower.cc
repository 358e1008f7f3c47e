#include "pushlab/track/tag_follower.h"

#include <algorithm>
#include <cmath>

namespace pushlab {
namespace {

// The largest image shift of a tag corner between two poses (px), through
// the pinhole alone: lens distortion changes a shift of a few pixels by a
// small fraction of itself.
double corner_shift_px(const TagPose& a, const TagPose& b, double size_m,
                       double fx) {
  const double s = size_m / 2;
  double shift = 0;
  for (const Eigen::Vector3d& corner :
       {Eigen::Vector3d(-s, s, 0), Eigen::Vector3d(s, s, 0),
        Eigen::Vector3d(s, -s, 0), Eigen::Vector3d(-s, -s, 0)}) {
    const Eigen::Vector3d pa = a.rotation * corner + a.translation;
    const Eigen::Vector3d pb = b.rotation * corner + b.translation;
    if (!(pa.z() > 0 && pb.z() > 0)) return INFINITY;
    shift = std::max(
        shift, fx * (pa.head<2>() / pa.z() - pb.head<2>() / pb.z()).norm());
  }
  return shift;
}

}  // namespace

std::optional<TagPose> TagFollower::start(long index) const {
  if (detect_every_ <= 1 || !have_last_ || index != last_index_ + 1 ||
      followed_ + 1 >= detect_every_) {
    return std::nullopt;
  }
  // The last pose as it is: a constant-velocity prediction fed back each
  // frame's residual error along the weakly determined tilt-depth direction
  // into the next start and grew it (0.25 deg within 5 frames of a push).
  return last_;
}

bool TagFollower::moved(const PhotometricResult& result, const TagPose& start,
                        double size_m) const {
  // Pixels are chosen near the edges where the start puts them: a start
  // more than this off the result chose them lopsided enough to move the
  // pose by up to ~0.01 deg (fast motion); from the result they are not.
  constexpr double kMaxShiftPx = 0.1;
  return result.ok &&
         corner_shift_px(result.pose, start, size_m, fx_) > kMaxShiftPx;
}

bool TagFollower::accept(const PhotometricResult& result, const TagPose& start,
                         double size_m) const {
  // The tag moves a pixel or two per frame at most in a push; a finger or
  // a lost tag moves the fit further, or makes it fit worse than the last
  // detected frame.
  constexpr double kMaxShiftPx = 4;
  constexpr double kMaxCostRatio = 3;
  return result.ok &&
         corner_shift_px(result.pose, start, size_m, fx_) <= kMaxShiftPx &&
         result.cost <= kMaxCostRatio * detected_cost_;
}

void TagFollower::keep(long index, const Candidate& kept, bool detected) {
  if (!kept.refined) {
    have_last_ = false;
    return;
  }
  last_ = kept.pose;
  last_index_ = index;
  have_last_ = true;
  if (detected) {
    followed_ = 0;
    detected_cost_ = kept.cost;
  } else {
    ++followed_;
  }
}

}  // namespace pushlab
