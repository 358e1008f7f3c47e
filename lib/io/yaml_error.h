#pragma once

#include <fmt/format.h>
#include <yaml-cpp/depthguard.h>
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

// What a YAML parse error says: yaml-cpp reports nesting past its depth
// limit (a YAML bomb or a runaway generator) as "bad file".
inline std::string yaml_syntax_message(const YAML::ParserException& e) {
  if (const auto* deep = dynamic_cast<const YAML::DeepRecursion*>(&e)) {
    return fmt::format(
        "YAML nested {} levels deep; expected plain keys, values and lists",
        deep->depth());
  }
  return fmt::format("YAML syntax error: {}", e.msg);
}

}  // namespace pushlab
