#pragma once

// Shared by the files that implement Figure (not part of its interface).

#include <string>

namespace pushlab::plot_detail {

// PLplot's default character height is large for a screen-sized PNG.
constexpr double kText = 0.62;

// PLplot reads '#' as its escape character.
inline std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    out += c;
    if (c == '#') out += '#';
  }
  return out;
}

}  // namespace pushlab::plot_detail
