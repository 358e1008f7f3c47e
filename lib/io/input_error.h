#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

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

// A setting of a computation that is out of range or missing, named by the
// fields of the settings struct (e.g. "pk_weights"), not by any program's
// option: the message refers to fields[i] as {i}. what() names the fields;
// a program names its own options with describe() (the CLI maps them to
// flags and exit 2).
class SettingError : public std::invalid_argument {
 public:
  SettingError(std::vector<std::string> fields, std::string message);
  // "FIELD: message" for the common case of one field.
  static SettingError of(const std::string& field, const std::string& message);

  const std::vector<std::string>& fields() const { return fields_; }
  // The message with every field replaced by name_of(field).
  std::string describe(
      const std::function<std::string(const std::string&)>& name_of) const;

 private:
  std::vector<std::string> fields_;
  std::string message_;
};

}  // namespace pushlab
