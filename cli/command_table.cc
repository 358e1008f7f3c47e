#include "command.h"

namespace pushlab {

std::function<int()> setup_batch_command(CLI::App& sub);
std::function<int()> setup_check_command(CLI::App& sub);
std::function<int()> setup_covariance_command(CLI::App& sub);
std::function<int()> setup_extract_command(CLI::App& sub);
std::function<int()> setup_fit_command(CLI::App& sub);
std::function<int()> setup_import_command(CLI::App& sub);
std::function<int()> setup_info_command(CLI::App& sub);
std::function<int()> setup_model_command(CLI::App& sub);
std::function<int()> setup_merge_command(CLI::App& sub);
std::function<int()> setup_repeatability_command(CLI::App& sub);
std::function<int()> setup_reward_map_command(CLI::App& sub);
std::function<int()> setup_robustness_command(CLI::App& sub);
std::function<int()> setup_synth_command(CLI::App& sub);
std::function<int()> setup_simulate_command(CLI::App& sub);
std::function<int()> setup_learn_command(CLI::App& sub);
std::function<int()> setup_suggest_command(CLI::App& sub);
std::function<int()> setup_explore_command(CLI::App& sub);

const std::vector<CommandSpec>& command_table() {
  static const std::vector<CommandSpec> table{
      {"info", "Validate a session and print what it holds (or a bag's topics)",
       setup_info_command},
      {"import",
       "Write a plain session directory from a ROS bag",
       setup_import_command,
       {"bag"}},
      {"synth", "Write a generated lab session with ground truth",
       setup_synth_command},
      {"extract",
       "Re-track the tag and compute the per-push features",
       setup_extract_command,
       {"session"}},
      {"check", "Compare extracted features with a session's truth/",
       setup_check_command},
      {"reward-map",
       "Haptic, visual and combined rewards over push directions",
       setup_reward_map_command,
       {"pushes"}},
      {"suggest",
       "The next push direction(s) and the believed best (6.3)",
       setup_suggest_command,
       {"pushes"}},
      {"covariance",
       "The covariance diagram of a push table, per sequence as well",
       setup_covariance_command,
       {"pushes"}},
      {"fit",
       "Fit the laws (distance, direction, stiffness, force balance)",
       setup_fit_command,
       {"pushes", "--model", "--compare", "--fingers"}},
      {"repeatability",
       "Spread of the features over each direction's repeats (4.3)",
       setup_repeatability_command,
       {"extract_dir"}},
      {"robustness",
       "Disturbances of the grasp and the pushes (4.7)",
       setup_robustness_command,
       {"extract_dir"}},
      {"model",
       "Predictions of the analytic push-and-support models (ch. 3)",
       setup_model_command,
       {"model"}},
      {"batch",
       "Run every session of an archive into one report",
       setup_batch_command,
       {"dirs"}},
      {"merge",
       "Join the reports of batch --shard runs into one",
       setup_merge_command,
       {"reports"}},
      {"simulate",
       "Train or evaluate the RBFN manipulation simulator",
       setup_simulate_command,
       {"pushes"}},
      {"learn",
       "Learn push paths in the simulator (REINFORCE, eNAC)",
       setup_learn_command,
       {"simulator"}},
      {"explore",
       "How many pushes each search needs to find the best (6.2)",
       setup_explore_command,
       {"simulator", "--pushes"}},
  };
  return table;
}

}  // namespace pushlab
