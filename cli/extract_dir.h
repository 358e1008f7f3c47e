#pragma once

// The output directory of `pushlab extract` as the analyses of it read it
// (repeatability, robustness).

#include <filesystem>
#include <string>

#include "pushlab/io/input_error.h"

namespace pushlab {

// EXTRACT_DIR/name, which must exist: exit 2 naming the file otherwise.
inline std::string required_extract_file(const std::string& dir,
                                         const std::string& name) {
  const std::filesystem::path path = std::filesystem::path(dir) / name;
  if (!std::filesystem::is_regular_file(path)) {
    throw_in_file(path.string(),
                  "not found: expected the output directory of pushlab "
                  "extract, which writes " +
                      name);
  }
  return path.string();
}

// EXTRACT_DIR/name, or empty when it is not there.
inline std::string optional_extract_file(const std::string& dir,
                                         const std::string& name) {
  const std::filesystem::path path = std::filesystem::path(dir) / name;
  return std::filesystem::is_regular_file(path) ? path.string() : "";
}

}  // namespace pushlab
