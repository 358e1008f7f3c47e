#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace pushlab {

// Options every subcommand shares (docs/cli.md).
struct CommonOptions {
  int jobs = 0;  // 0: all cores
  bool quiet = false;
  bool verbose = false;
};

// Adds -j/-q/-v to a subcommand.
void add_common_options(CLI::App& sub, CommonOptions& options);
// Resolved -j value (>= 1).
int resolved_jobs(const CommonOptions& options);

// The command line as given, for provenance.json.
const std::vector<std::string>& command_line();
void set_command_line(int argc, char** argv);

// One subcommand: `setup` adds its options to `sub` and returns what runs
// when it is chosen (the exit code). `inputs` names the options that give
// what it reads (a positional by its name, an option by its long flag), so
// that main refuses an -o among them before anything runs.
struct CommandSpec {
  const char* name;
  const char* summary;
  std::function<std::function<int()>(CLI::App& sub)> setup;
  std::vector<std::string> inputs = {};
};

// Exit 2 (OutputError) when the chosen command's -o is, lies inside or
// contains one of its `inputs` (lib/io/output_apart.h).
void refuse_output_among_inputs(CLI::App& sub, const CommandSpec& spec);

// Every subcommand, in --help order. Only working commands are registered.
const std::vector<CommandSpec>& command_table();

}  // namespace pushlab
