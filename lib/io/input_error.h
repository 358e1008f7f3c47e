#pragma once

#include <cstddef>
#include <functional>
#include <map>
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

// The texts the throw_* functions throw, for messages built in pieces.
std::string at_line_text(const std::string& file, long line,
                         const std::string& message);
std::string at_key_text(const std::string& file, const std::string& key,
                        const std::string& message);

// Every problem of one input file found in one pass, so that a user fixes
// them all in one round instead of one per run. Each entry is located text
// ("FILE:LINE: ..."); entries of one kind (e.g. a bad cell of one column) are
// listed kListedPerKind times and then only counted.
class InputProblems {
 public:
  static constexpr int kListedPerKind = 5;

  explicit InputProblems(std::string file) : file_(std::move(file)) {}

  void at_line(long line, const std::string& message,
               const std::string& kind = "");
  void in_file(const std::string& message);
  // A key of another file (session.yaml) that this file's problems stem from.
  void at_key(const std::string& file, const std::string& key,
              const std::string& message);
  // A closing line (e.g. the fix for several problems together); only shown
  // when there is a problem.
  void note(const std::string& text) { notes_.push_back(text); }

  bool empty() const { return entries_.empty(); }
  size_t size() const;
  // One InputError: a single problem as throw_at_line words it, or
  // "FILE: N problems:" and one indented line each, then the notes.
  void throw_if_any() const;

 private:
  struct Entry {
    std::string text;
    std::string kind;
    int listed_of_kind = 1;  // its rank among the listed ones of its kind
    int more = 0;            // further problems of its kind, not listed
    long last_line = 0;      // the line of the last of those
  };
  void add(std::string text, const std::string& kind, long line);

  std::string file_;
  std::vector<Entry> entries_;
  std::map<std::string, size_t> by_kind_;  // kind -> its counting entry
  std::vector<std::string> notes_;
};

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
