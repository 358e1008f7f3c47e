#include "pushlab/io/output_dir.h"

#include <fmt/format.h>
#include <unistd.h>

#include <fstream>
#include <system_error>

namespace fs = std::filesystem;

namespace pushlab {

OutputDir::OutputDir(const fs::path& dir) : dir_(dir) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec || !fs::is_directory(dir_)) {
    throw OutputError(fmt::format("{}: cannot create output directory ({})",
                                  dir_.string(), ec.message()));
  }
  staging_ = dir_ / fmt::format(".pushlab-staging-{}", ::getpid());
  fs::remove_all(staging_, ec);
  fs::create_directories(staging_, ec);
  if (ec) {
    throw OutputError(fmt::format("{}: cannot write into output directory ({})",
                                  dir_.string(), ec.message()));
  }
}

OutputDir::~OutputDir() {
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

fs::path OutputDir::path(const std::string& relative) {
  const fs::path p = staging_ / relative;
  fs::create_directories(p.parent_path());
  return p;
}

void OutputDir::write_text(const std::string& relative,
                           const std::string& text) {
  const fs::path p = path(relative);
  std::ofstream out(p, std::ios::binary);
  out << text;
  if (!out) {
    throw std::runtime_error(fmt::format("{}: write failed", p.string()));
  }
}

void OutputDir::commit() {
  if (committed_) return;
  // Walk the staged tree; rename files into place, creating folders.
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(staging_)) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  for (const auto& file : files) {
    const fs::path target = dir_ / fs::relative(file, staging_);
    fs::create_directories(target.parent_path());
    std::error_code ec;
    if (fs::is_directory(target)) fs::remove_all(target, ec);
    fs::rename(file, target);
  }
  committed_ = true;
}

void write_file_atomic(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + fmt::format(".tmp-{}", ::getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) {
      throw std::runtime_error(fmt::format("{}: write failed", path.string()));
    }
  }
  fs::rename(tmp, path);
}

}  // namespace pushlab
