#pragma once

#include <stdexcept>
#include <string>

namespace pushlab {

// Bad usage of a command (an option out of range, options that do not go
// together); main() maps it to exit 2.
class UsageError : public std::runtime_error {
 public:
  explicit UsageError(const std::string& message)
      : std::runtime_error(message) {}
};

// The command-line option that sets a settings field of lib (the fields a
// SettingError names), e.g. "pk_weights" -> "--pk-weights"; a field no option
// sets comes back as it is.
std::string option_for_field(const std::string& field);

}  // namespace pushlab
