#pragma once

// Test helper: z-scores (error / stated sd) of one quantity, and the
// per-frame and per-push errors of a track and its features against a
// generated session's truth.
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "pushlab/features/push_features.h"
#include "pushlab/features/rotation.h"
#include "pushlab/io/csv_reader.h"

namespace pushlab::test {

struct ZScores {
  std::vector<double> z;
  void add(double error, double sd) {
    if (sd > 0 && std::isfinite(error)) z.push_back(error / sd);
  }
  double mean() const {
    double s = 0;
    for (double v : z) s += v;
    return s / static_cast<double>(z.size());
  }
  double sd() const {
    const double m = mean();
    double s = 0;
    for (double v : z) s += (v - m) * (v - m);
    return std::sqrt(s / static_cast<double>(z.size() - 1));
  }
};

struct Calibration {
  ZScores rotation[3], position[3];  // per frame, object / camera axes
  ZScores vr[3], rot, delta, trans;  // per push
};

// Every detected frame against the true poses (rotation error e of
// R = R_true Exp(e), in the object frame); `use` picks the frames.
template <typename Use>
void add_frame_errors(Calibration& c, const Track& track,
                      const std::vector<Eigen::Matrix3d>& rotation,
                      const std::vector<Eigen::Vector3d>& position, Use use) {
  for (size_t i = 0; i < track.frames.size() && i < rotation.size(); ++i) {
    const TrackedFrame& f = track.frames[i];
    if (!f.detected || !use(i)) continue;
    const Eigen::Vector3d e =
        rotation_vector(rotation[i].transpose() * f.rotation);
    for (int k = 0; k < 3; ++k) {
      c.rotation[k].add(e[k], f.rotation_sd_rad[k]);
      c.position[k].add(f.position_m[k] - position[i][k], f.position_sd_m[k]);
    }
  }
}

// Each push with visual features against the true ones.
inline void add_push_errors(Calibration& c, const SessionFeatures& measured,
                            const std::vector<VisualFeatures>& truth) {
  for (size_t i = 0; i < measured.pushes.size() && i < truth.size(); ++i) {
    const VisualFeatures& v = measured.pushes[i].visual;
    const VisualFeatures& t = truth[i];
    if (!v.rotation_vector || !t.rotation_vector) continue;
    for (int k = 0; k < 3; ++k) {
      c.vr[k].add((*v.rotation_vector)[k] - (*t.rotation_vector)[k],
                  (*v.rotation_vector_sd)[k]);
    }
    if (v.rot_sd_deg) c.rot.add(*v.rot_deg - *t.rot_deg, *v.rot_sd_deg);
    c.delta.add(*v.delta_deg - *t.delta_deg, *v.delta_sd_deg);
    if (v.trans_sd_mm) {
      c.trans.add(*v.trans_mm - *t.trans_mm, *v.trans_sd_mm);
    }
  }
}

inline void print_calibration(const std::string& title, const Calibration& c) {
  auto line = [](const std::string& name, const ZScores& z) {
    if (z.z.empty()) return;  // e.g. pushes, for a split by frames
    std::printf("  %-6s n %5zu  mean %+.2f  sd %.2f\n", name.c_str(),
                z.z.size(), z.mean(), z.sd());
  };
  std::printf("%s: z-scores against truth\n", title.c_str());
  const char* axes[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k)
    line(std::string("rot ") + axes[k], c.rotation[k]);
  for (int k = 0; k < 3; ++k)
    line(std::string("pos ") + axes[k], c.position[k]);
  for (int k = 0; k < 3; ++k) line(std::string("vr_") + axes[k], c.vr[k]);
  line("rot", c.rot);
  line("delta", c.delta);
  line("trans", c.trans);
  std::fflush(stdout);
}

}  // namespace pushlab::test
