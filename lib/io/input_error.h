#pragma once

#include <stdexcept>
#include <string>

namespace pushlab {

// Bad input: a file that does not follow the session format. The message names
// the file, the line or key, and what was expected; the CLI maps it to exit 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message)
      : std::runtime_error(message) {}
};

// "FILE:LINE: message"
[[noreturn]] void throw_at_line(const std::string& file, long line,
                                const std::string& message);
// "FILE: key 'KEY': message"
[[noreturn]] void throw_at_key(const std::string& file, const std::string& key,
                               const std::string& message);
// "FILE: message"
[[noreturn]] void throw_in_file(const std::string& file,
                                const std::string& message);

// Bad usage of a command (an option out of range); also exit 2.
class UsageError : public std::runtime_error {
 public:
  explicit UsageError(const std::string& message)
      : std::runtime_error(message) {}
};

}  // namespace pushlab
