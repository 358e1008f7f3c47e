#include "command.h"

namespace pushlab {
// placeholder until implemented
std::function<int()> setup_info_command(CLI::App& sub) {
  return [] { return 2; };
}
}  // namespace pushlab
