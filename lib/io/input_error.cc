#include "pushlab/io/input_error.h"

#include <fmt/args.h>
#include <fmt/format.h>

namespace pushlab {

void throw_at_line(const std::string& file, long line,
                   const std::string& message) {
  throw InputError(fmt::format("{}:{}: {}", file, line, message));
}

void throw_at_key(const std::string& file, const std::string& key,
                  const std::string& message) {
  throw InputError(fmt::format("{}: key '{}': {}", file, key, message));
}

void throw_in_file(const std::string& file, const std::string& message) {
  throw InputError(fmt::format("{}: {}", file, message));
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
