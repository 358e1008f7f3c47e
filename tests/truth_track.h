#pragma once

// Test helper: a Track made from a generated session's truth/poses.csv, the
// tracker's ideal output. Never used by the commands themselves.
#include <Eigen/Geometry>
#include <filesystem>
#include <vector>

#include "pushlab/io/csv_reader.h"
#include "pushlab/track/track.h"

namespace pushlab::test {

inline Track track_from_truth(const std::filesystem::path& session_dir) {
  const CsvTable c = read_csv((session_dir / "truth" / "poses.csv").string());
  const int t = c.require_column("t"), rx = c.require_column("rx"),
            ry = c.require_column("ry"), rz = c.require_column("rz"),
            tx = c.require_column("tx"), ty = c.require_column("ty"),
            tz = c.require_column("tz");
  Track track;
  for (size_t i = 0; i < c.rows.size(); ++i) {
    TrackedFrame f;
    f.frame = static_cast<long>(i);
    f.t = c.number(i, t);
    f.detected = true;
    const Eigen::Vector3d v(c.number(i, rx), c.number(i, ry), c.number(i, rz));
    const double a = v.norm();
    f.rotation = a > 0 ? Eigen::AngleAxisd(a, v / a).toRotationMatrix()
                       : Eigen::Matrix3d::Identity();
    f.position_m = {c.number(i, tx), c.number(i, ty), c.number(i, tz)};
    f.margin = 100;
    track.frames.push_back(f);
  }
  track.frames_read = static_cast<long>(track.frames.size());
  return track;
}

// Per frame of truth/frames.csv: whether the tag is in view and not
// occluded, the frames accuracy and calibration are judged on.
inline std::vector<bool> clear_frames(
    const std::filesystem::path& session_dir) {
  const CsvTable c = read_csv((session_dir / "truth" / "frames.csv").string());
  const int in_view = c.require_column("tag_in_view");
  const int occluded = c.require_column("occluded_frac");
  std::vector<bool> clear;
  for (size_t i = 0; i < c.rows.size(); ++i) {
    clear.push_back(c.number(i, in_view) == 1 && c.number(i, occluded) == 0);
  }
  return clear;
}

}  // namespace pushlab::test
