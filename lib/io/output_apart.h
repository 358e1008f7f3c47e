#pragma once

#include <filesystem>
#include <vector>

namespace pushlab {

// Throws OutputError when the output directory `out` is, lies inside or
// contains one of `inputs` (both resolved, symlinks followed): a command never
// writes into what it reads, so `extract s1 -o s1` cannot replace the
// session's own files.
void check_output_apart(const std::filesystem::path& out,
                        const std::vector<std::filesystem::path>& inputs);

}  // namespace pushlab
