#pragma once

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <string>

#include "pushlab/io/input_error.h"

namespace pushlab {

// "FILE: key 'KEY': message (line N)": the YAML readers' error, with the
// node's line when yaml-cpp knows it.
[[noreturn]] inline void throw_at_yaml_key(const std::string& file,
                                           const std::string& key,
                                           const YAML::Node& node,
                                           const std::string& message) {
  const YAML::Mark mark = node.Mark();
  if (mark.is_null() || mark.line < 0) throw_at_key(file, key, message);
  throw_at_key(file, key, fmt::format("{} (line {})", message, mark.line + 1));
}

}  // namespace pushlab
