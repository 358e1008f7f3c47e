#include "vector_option.h"

#include <fmt/format.h>

#include "pushlab/io/csv_reader.h"
#include "usage_error.h"

namespace pushlab {

std::optional<Vec3> parse_vec3(const std::string& text,
                               const std::string& option) {
  if (text.empty()) return std::nullopt;
  Vec3 v{};
  size_t start = 0;
  for (int k = 0; k < 3; ++k) {
    const size_t end = k < 2 ? text.find(',', start) : text.size();
    const auto value =
        end == std::string::npos
            ? std::nullopt
            : parse_finite_double(text.substr(start, end - start));
    if (!value || (k == 2 && text.find(',', start) != std::string::npos)) {
      throw UsageError(fmt::format("{}: expected three numbers a,b,c, got '{}'",
                                   option, text));
    }
    v[k] = *value;
    start = end + 1;
  }
  return v;
}

}  // namespace pushlab
