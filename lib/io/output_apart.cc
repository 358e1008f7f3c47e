#include "pushlab/io/output_apart.h"

#include <fmt/format.h>

#include <algorithm>
#include <system_error>

#include "pushlab/io/output_dir.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

// Absolute, symlinks resolved, without a trailing separator.
fs::path resolved(const fs::path& p) {
  std::error_code ec;
  fs::path r = fs::weakly_canonical(fs::absolute(p), ec);
  if (ec) r = fs::absolute(p).lexically_normal();
  if (r.filename().empty() && r.has_relative_path()) r = r.parent_path();
  return r;
}

// Whether `inner` is `outer` or lies below it.
bool within(const fs::path& inner, const fs::path& outer) {
  const auto [o, i] =
      std::mismatch(outer.begin(), outer.end(), inner.begin(), inner.end());
  return o == outer.end();
}

}  // namespace

void check_output_apart(const fs::path& out,
                        const std::vector<fs::path>& inputs) {
  const fs::path o = resolved(out);
  for (const fs::path& input : inputs) {
    if (input.empty()) continue;
    const fs::path i = resolved(input);
    const char* how = o == i         ? "is"
                      : within(o, i) ? "lies inside"
                      : within(i, o) ? "contains"
                                     : nullptr;
    if (!how) continue;
    throw OutputError(fmt::format(
        "{}: the output directory {} the input {}; pushlab never writes into "
        "its inputs: give an output directory apart from them",
        out.string(), how, input.string()));
  }
}

}  // namespace pushlab
