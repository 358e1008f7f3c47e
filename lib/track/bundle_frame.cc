#include "pushlab/track/bundle_frame.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "pushlab/track/tag_candidates.h"

namespace pushlab {
namespace {

std::optional<Eigen::Matrix3d> reference_rotation(
    const std::vector<TagView>& views,
    const std::vector<BundleTagLayout>& layout,
    const Eigen::Matrix3d* previous) {
  if (views.size() > 1) {
    std::vector<size_t> tags;
    std::vector<std::vector<Eigen::Matrix3d>> candidates;
    for (const TagView& view : views) {
      tags.push_back(view.layout_index);
      candidates.emplace_back();
      for (const Candidate& c : view.candidates) {
        candidates.back().push_back(c.pose.rotation);
      }
    }
    return consensus_bundle_rotation(layout, tags, candidates);
  }
  if (previous != nullptr) return *previous;
  return std::nullopt;
}

}  // namespace

BundleFrame fuse_views(const std::vector<TagView>& views,
                       const std::vector<BundleTagLayout>& layout,
                       const CameraModel& camera,
                       const Eigen::Matrix3d* previous, double chi2_gate) {
  BundleFrame out;
  const std::optional<Eigen::Matrix3d> reference =
      reference_rotation(views, layout, previous);
  std::vector<TagMeasurement> measurements;
  std::vector<const TagView*> measured_views;
  std::vector<size_t> chosen;  // per measurement, its view's candidate
  for (const TagView& view : views) {
    if (view.candidates.empty()) continue;
    size_t k = 0;
    if (reference) {
      const Eigen::Matrix3d expected =
          *reference * layout[view.layout_index].rotation;
      for (size_t i = 1; i < view.candidates.size(); ++i) {
        if (rotation_angle(view.candidates[i].pose.rotation, expected) <
            rotation_angle(view.candidates[k].pose.rotation, expected)) {
          k = i;
        }
      }
    } else {
      k = choose_candidate(view.candidates, nullptr);
    }
    measurements.push_back({view.layout_index, view.candidates[k].pose,
                            view.candidates[k].covariance,
                            view.candidates[k].shear.sensitivity});
    measured_views.push_back(&view);
    chosen.push_back(k);
  }
  if (measurements.empty()) return out;
  const RobustBundleFit robust =
      fuse_bundle_robust(layout, measurements, chi2_gate);
  if (!robust.fit.ok) return out;
  out.ok = true;
  out.dropped = robust.dropped;
  out.fused.pose = robust.fit.pose;
  out.fused.covariance = robust.fit.covariance;
  out.fused.shear.sensitivity = robust.fit.shear_sensitivity;
  double sum = 0;
  for (size_t i : robust.kept) {
    const TagView& view = *measured_views[i];
    const BundleTagLayout& tag = layout[view.layout_index];
    out.refined = out.refined || view.candidates[chosen[i]].refined;
    TagPose pose;
    pose.rotation = out.fused.pose.rotation * tag.rotation;
    pose.translation =
        out.fused.pose.translation + out.fused.pose.rotation * tag.position;
    const double rms =
        corner_rms(camera, pose, view.detection.corners, tag.size_m);
    sum += rms * rms;
    out.margin = std::max(out.margin, view.detection.margin);
  }
  out.reproj_px = std::sqrt(sum / static_cast<double>(robust.kept.size()));
  out.fused.pose.reproj_px = out.reproj_px;
  return out;
}

}  // namespace pushlab
