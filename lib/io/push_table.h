#pragma once

#include <string>
#include <vector>

namespace pushlab {

// The columns of `pushlab extract`'s pushes.csv (docs/cli.md), before the
// carried-through push-log columns. Downstream commands find them by name.
inline const std::vector<std::string>& push_table_columns() {
  static const std::vector<std::string> columns{
      "session",      "push_id",   "sequence",   "theta_deg",    "alpha_deg",
      "distance_mm",  "t_start",   "pk1",        "pk2",          "pk3",
      "pk4",          "vr_x",      "vr_y",       "vr_z",         "rot_deg",
      "delta_deg",    "yaw_deg",   "pitch_deg",  "roll_deg",     "trans_mm",
      "tracked_frac", "haptic_ok", "visual_ok",  "slip",         "vr_x_sd",
      "vr_y_sd",      "vr_z_sd",   "rot_sd_deg", "delta_sd_deg", "trans_sd_mm"};
  return columns;
}

}  // namespace pushlab
