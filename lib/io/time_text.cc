#include "pushlab/io/time_text.h"

#include <fmt/format.h>

namespace pushlab {

std::string seconds_text(double seconds) {
  std::string text = fmt::format("{:.6f}", seconds);
  const size_t point = text.find('.');
  if (point != std::string::npos) {
    text.erase(text.find_last_not_of('0') + 1);
    if (text.back() == '.') text.pop_back();
  }
  return text == "-0" ? "0" : text;
}

}  // namespace pushlab
