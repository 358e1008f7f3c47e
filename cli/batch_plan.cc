// The plan of one batch session: which analyses its experiment type calls
// for, with which of the session's settings.

#include <fmt/format.h>

#include "batch.h"
#include "pushlab/io/csv_writer.h"

namespace pushlab {
namespace {

std::string in_report(const std::string& relative) {
  return std::string(kReportDir) + "/" + relative;
}

// "x,y,z" of the session's V_r', exactly as read (reward-map normalises).
std::string axis_text(const std::array<double, 3>& axis) {
  return fmt::format("{},{},{}", format_number(axis[0]), format_number(axis[1]),
                     format_number(axis[2]));
}

// reward-map about the session's own axis: the thesis defaults of the
// manipulation fill only what the session does not say.
BatchStep reward_map_step(const SessionManifest& m, const std::string& pushes,
                          bool sensitivity) {
  BatchStep step{
      "reward-map",
      {"reward-map", pushes, "-o", in_report("reward-map"), "--manipulation",
       m.manipulation, "--axis", axis_text(m.expected_axis)}};
  if (sensitivity) step.args.push_back("--sensitivity");
  return step;
}

}  // namespace

std::vector<BatchStep> plan_for_session(const SessionManifest& m) {
  std::vector<BatchStep> steps;
  steps.push_back(
      {"extract", {"extract", kSessionDir, "-o", in_report("extract")}});
  const std::string pushes = in_report("extract/pushes.csv");
  const std::string& e = m.experiment;
  const auto fit = [&](const std::string& dir, bool by_means) {
    BatchStep step{"fit", {"fit", pushes, "-o", in_report(dir)}};
    if (by_means) step.args.push_back("--by-means");
    steps.push_back(step);
  };
  // Chapter 4 and section 5.2.2, experiment by experiment.
  if (e == "multi-direction") {
    // Section 4.5: the maps, and whether the best direction survives
    // other expected features (Figs. 4.18, 4.23).
    steps.push_back(reward_map_step(m, pushes, true));
  } else if (e == "other") {
    steps.push_back(reward_map_step(m, pushes, false));
  } else if (e == "density") {
    steps.push_back(reward_map_step(m, pushes, false));
    fit("fit", false);
    // Section 5.2.2: the density pushes train the simulator.
    steps.push_back({"simulate train",
                     {"simulate", "train", pushes, "-o", in_report("simulate"),
                      "--manipulation", m.manipulation, "--axis",
                      axis_text(m.expected_axis)}});
  } else if (e == "multi-distance") {
    // Section 4.4: the laws over all pushes and, as the thesis fits them,
    // over the per-distance means.
    fit("fit", false);
    fit("fit-means", true);
    // Fig. 4.15: the covariance diagram, over all pushes and per sequence.
    steps.push_back(
        {"covariance",
         {"covariance", pushes, "-o", in_report("covariance"), "--manipulation",
          m.manipulation, "--axis", axis_text(m.expected_axis)}});
  } else if (e == "hybrid-direction" || e == "hybrid-distance") {
    fit("fit", false);
  } else if (e == "repeatability" || e == "robustness") {
    // Sections 4.3 and 4.7, from extract's series and signals.
    steps.push_back({e, {e, in_report("extract"), "-o", in_report(e)}});
  }
  return steps;
}

}  // namespace pushlab
