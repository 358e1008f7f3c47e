#include "pushlab/track/coding_error.h"

#include <algorithm>
#include <cmath>

#include "pushlab/track/so3.h"

namespace pushlab {
namespace {

constexpr int kSide = 3;  // inter-coded frames on each side of an intra one

// Least-squares weights of a + c k^2 through k = +-1, +-2, +-3, at k = 0
// (the linear and cubic terms cancel by symmetry): (196 - 28 k^2) / 392.
constexpr double kWeight[kSide] = {168.0 / 392, 84.0 / 392, -56.0 / 392};

bool usable(const std::vector<TrackedFrame>& frames, size_t i) {
  if (i < kSide || i + kSide >= frames.size()) return false;
  const TrackedFrame& f = frames[i];
  if (!f.detected || f.inter_coded) return false;
  for (int k = -kSide; k <= kSide; ++k) {
    if (k == 0) continue;
    const TrackedFrame& n = frames[i + k];
    if (!n.detected || !n.inter_coded || n.frame != f.frame + k) return false;
  }
  return true;
}

// The intra frame's pose less the neighbours' quadratic, per coordinate,
// and the measurement variance of that difference.
void jump(const std::vector<TrackedFrame>& frames, size_t i,
          Eigen::Matrix<double, 6, 1>& d, Eigen::Matrix<double, 6, 1>& noise) {
  const TrackedFrame& f = frames[i];
  Eigen::Matrix<double, 6, 1> predicted = Eigen::Matrix<double, 6, 1>::Zero();
  noise << f.rotation_sd_rad.cwiseAbs2(), f.position_sd_m.cwiseAbs2();
  for (int k = -kSide; k <= kSide; ++k) {
    if (k == 0) continue;
    const TrackedFrame& n = frames[i + k];
    const double w = kWeight[std::abs(k) - 1];
    // Neighbour in the intra frame's tangent space: R_n = R_i Exp(e).
    predicted.head<3>() +=
        w * log_rotation(f.rotation.transpose() * n.rotation);
    predicted.tail<3>() += w * (n.position_m - f.position_m);
    Eigen::Matrix<double, 6, 1> v;
    v << n.rotation_sd_rad.cwiseAbs2(), n.position_sd_m.cwiseAbs2();
    noise += w * w * v;
  }
  d = -predicted;
}

bool moved(const TrackedFrame& anchor, const TrackedFrame& f) {
  const Eigen::Vector3d turn =
      log_rotation(anchor.rotation.transpose() * f.rotation);
  const Eigen::Vector3d move = f.position_m - anchor.position_m;
  for (int c = 0; c < 3; ++c) {
    const double r = std::max(anchor.rotation_sd_rad[c], f.rotation_sd_rad[c]);
    const double p = std::max(anchor.position_sd_m[c], f.position_sd_m[c]);
    if (std::abs(turn[c]) > kMovedSd * r || std::abs(move[c]) > kMovedSd * p) {
      return true;
    }
  }
  return false;
}

}  // namespace

std::vector<bool> moved_since_intra(const std::vector<TrackedFrame>& frames) {
  std::vector<bool> out(frames.size(), true);
  const TrackedFrame* anchor = nullptr;
  for (size_t i = 0; i < frames.size(); ++i) {
    const TrackedFrame& f = frames[i];
    if (!f.inter_coded) {
      anchor = f.detected ? &f : nullptr;
      out[i] = false;
    } else if (f.detected && anchor != nullptr) {
      out[i] = moved(*anchor, f);
    }
  }
  return out;
}

CodingError estimate_coding_error(const std::vector<TrackedFrame>& measured,
                                  const std::vector<TrackedFrame>& moving,
                                  long min_intra) {
  CodingError out;
  for (const TrackedFrame& f : measured) {
    out.inter_frames += f.detected && f.inter_coded;
  }
  if (out.inter_frames == 0) return out;
  const std::vector<bool> moved = moved_since_intra(moving);
  Eigen::Matrix<double, 6, 1> sum = Eigen::Matrix<double, 6, 1>::Zero();
  for (size_t i = 0; i < measured.size(); ++i) {
    if (!usable(measured, i)) continue;
    bool any = false;
    for (int k = -kSide; k <= kSide; ++k) any = any || moved[i + k];
    if (!any) continue;
    Eigen::Matrix<double, 6, 1> d, noise;
    jump(measured, i, d, noise);
    if (!d.allFinite() || !noise.allFinite()) continue;
    sum += d.cwiseAbs2() - noise;
    ++out.intra_frames;
  }
  if (out.intra_frames < min_intra) {
    out.sd.setConstant(NAN);
    return out;
  }
  out.sd =
      (sum / static_cast<double>(out.intra_frames)).cwiseMax(0).cwiseSqrt();
  return out;
}

void add_coding_error(std::vector<TrackedFrame>& frames,
                      const CodingError& coding) {
  if (!coding.sd.allFinite() || coding.sd.isZero()) return;
  const Eigen::Vector3d rotation = coding.sd.head<3>().cwiseAbs2();
  const Eigen::Vector3d position = coding.sd.tail<3>().cwiseAbs2();
  const std::vector<bool> moved = moved_since_intra(frames);
  for (size_t i = 0; i < frames.size(); ++i) {
    TrackedFrame& f = frames[i];
    if (!f.detected || !moved[i]) continue;
    f.rotation_sd_rad = (f.rotation_sd_rad.cwiseAbs2() + rotation).cwiseSqrt();
    f.position_sd_m = (f.position_sd_m.cwiseAbs2() + position).cwiseSqrt();
  }
}

}  // namespace pushlab
