#pragma once

#include <map>
#include <random>
#include <string>
#include <vector>

#include "pushlab/io/output_dir.h"
#include "pushlab/io/session_manifest.h"
#include "pushlab/synth/session_bag.h"
#include "pushlab/synth/session_generator.h"

namespace pushlab {

// The BioTac log of a generated session from the noise-free PDC of every
// finger at the BioTac times (session clock): integer counts with sensor
// noise on the BioTac clock (session time - clock_offset_s + start_s), as
// biotac.csv in the native or the ROS form, or, with `bag`, as the bag's
// sr_robot_msgs/BiotacAll messages. The ROS CSV form's clock starts at an
// epoch, which it writes into the manifest.
void write_biotac_log(const SynthOptions& options, double start_s,
                      const std::vector<double>& biotac_t,
                      const std::map<std::string, std::vector<double>>& clean,
                      SessionManifest& manifest, OutputDir& out,
                      SessionBagWriter* bag, std::mt19937_64& rng);

}  // namespace pushlab
