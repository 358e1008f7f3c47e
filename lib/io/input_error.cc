#include "io/input_error.h"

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

}  // namespace pushlab
