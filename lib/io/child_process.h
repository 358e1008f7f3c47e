#pragma once

#include <string>
#include <vector>

namespace pushlab {

// How a child process ended.
struct ChildResult {
  int exit_code = -1;  // the child's exit status, or -1 when signalled
  int signal = 0;      // the signal that ended it, or 0
  std::string error;   // why it could not be started, or empty
  bool ok() const { return error.empty() && signal == 0 && exit_code == 0; }
};

// Runs `argv` (argv[0] is the executable's path, no PATH search) with stdin
// from /dev/null and stdout and stderr appended to `log_path`, and waits.
ChildResult run_child(const std::vector<std::string>& argv,
                      const std::string& log_path);

// The running executable's own path (/proc/self/exe), so that batch runs
// the very pushlab it is.
std::string own_executable();

}  // namespace pushlab
