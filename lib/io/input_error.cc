#include "pushlab/io/input_error.h"

#include <fmt/args.h>
#include <fmt/format.h>

namespace pushlab {

std::string at_line_text(const std::string& file, long line,
                         const std::string& message) {
  return fmt::format("{}:{}: {}", file, line, message);
}

std::string at_key_text(const std::string& file, const std::string& key,
                        const std::string& message) {
  return fmt::format("{}: key '{}': {}", file, key, message);
}

void throw_at_line(const std::string& file, long line,
                   const std::string& message) {
  throw InputError(at_line_text(file, line, message));
}

void throw_at_key(const std::string& file, const std::string& key,
                  const std::string& message) {
  throw InputError(at_key_text(file, key, message));
}

void throw_in_file(const std::string& file, const std::string& message) {
  throw InputError(fmt::format("{}: {}", file, message));
}

// A kind past kListedPerKind is only counted, on its last listed entry.
void InputProblems::add(std::string text, const std::string& kind, long line) {
  const auto it = kind.empty() ? by_kind_.end() : by_kind_.find(kind);
  if (it != by_kind_.end() &&
      entries_[it->second].listed_of_kind >= kListedPerKind) {
    Entry& last = entries_[it->second];
    ++last.more;
    last.last_line = line;
    return;
  }
  const int listed =
      it == by_kind_.end() ? 1 : entries_[it->second].listed_of_kind + 1;
  entries_.push_back({std::move(text), kind, listed});
  if (!kind.empty()) by_kind_[kind] = entries_.size() - 1;
}

void InputProblems::at_line(long line, const std::string& message,
                            const std::string& kind) {
  add(at_line_text(file_, line, message), kind, line);
}

void InputProblems::in_file(const std::string& message) {
  add(fmt::format("{}: {}", file_, message), "", 0);
}

void InputProblems::at_key(const std::string& file, const std::string& key,
                           const std::string& message) {
  add(at_key_text(file, key, message), "", 0);
}

size_t InputProblems::size() const {
  size_t n = entries_.size();
  for (const Entry& e : entries_) n += static_cast<size_t>(e.more);
  return n;
}

void InputProblems::throw_if_any() const {
  if (entries_.empty()) return;
  std::string text;
  if (size() == 1) {
    text = entries_[0].text;
  } else {
    text = fmt::format("{}: {} problems:", file_, size());
    for (const Entry& e : entries_) {
      text += "\n  " + e.text;
      if (e.more > 0) {
        text += fmt::format("\n  {}: {} more line{} with {}, the last line {}",
                            file_, e.more, e.more == 1 ? "" : "s", e.kind,
                            e.last_line);
      }
    }
  }
  for (const std::string& note : notes_) text += "\n  " + note;
  throw InputError(text);
}

namespace {

std::string format_fields(
    const std::string& message, const std::vector<std::string>& fields,
    const std::function<std::string(const std::string&)>& name_of) {
  fmt::dynamic_format_arg_store<fmt::format_context> args;
  for (const std::string& f : fields) args.push_back(name_of(f));
  return fmt::vformat(message, args);
}

std::string field_itself(const std::string& field) { return field; }

}  // namespace

SettingError::SettingError(std::vector<std::string> fields, std::string message)
    : std::invalid_argument(format_fields(message, fields, field_itself)),
      fields_(std::move(fields)),
      message_(std::move(message)) {}

SettingError SettingError::of(const std::string& field,
                              const std::string& message) {
  return SettingError({field}, "{0}: " + message);
}

std::string SettingError::describe(
    const std::function<std::string(const std::string&)>& name_of) const {
  return format_fields(message_, fields_, name_of);
}

}  // namespace pushlab
