#include "fuzz_target.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "pushlab/io/input_error.h"

namespace fs = std::filesystem;

namespace pushlab::fuzz {

std::vector<FuzzTarget>& fuzz_targets() {
  static std::vector<FuzzTarget> targets;
  return targets;
}

std::optional<std::string> run_fuzz_input(FuzzEntry entry,
                                          std::string_view bytes) {
  // PUSHLAB_FUZZ_VERBOSE=1: say what each input got, to check that the
  // seeds are accepted and a regression input is answered as it should be.
  static const bool verbose = std::getenv("PUSHLAB_FUZZ_VERBOSE") != nullptr;
  std::optional<std::string> rejected;
  try {
    entry(bytes);
  } catch (const InputError& e) {
    rejected = e.what();
  } catch (const SettingError& e) {
    rejected = e.what();
  }
  if (verbose) {
    std::fprintf(stderr, "pushlab fuzz: %s\n",
                 rejected ? rejected->c_str() : "accepted");
  }
  return rejected;
}

namespace {

void remove_fuzz_dir() {
  std::error_code ec;
  fs::remove_all(fuzz_dir(), ec);
}

}  // namespace

const std::string& fuzz_dir() {
  // Per process: scripts/fuzz runs two targets at once, and a directory
  // name (not only a file name) is what session readers are given.
  // Never destroyed: the exit handler that removes it runs after static
  // destructors.
  static const std::string* dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    const fs::path d = fs::path(tmp && *tmp ? tmp : "/tmp") /
                       ("pushlab-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(d);
    std::atexit(remove_fuzz_dir);
    return new std::string(d.string());
  }();
  return *dir;
}

std::string write_fuzz_file(const std::string& name, std::string_view bytes) {
  const fs::path path = fs::path(fuzz_dir()) / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path.string();
}

}  // namespace pushlab::fuzz
