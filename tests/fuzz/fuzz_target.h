#pragma once

// A fuzz target: one reader of user data fed arbitrary bytes. The same
// entry runs under libFuzzer (tests/fuzz/CMakeLists.txt, PUSHLAB_FUZZ=ON)
// and in the regular build's replay test (tests/fuzz_replay_test.cc), which
// feeds it the seed corpus and every input a fuzzer once crashed on.
//
// A reader answers bad input with InputError or SettingError; run_fuzz_input
// takes those as the expected outcome. Any other exception escapes: under
// libFuzzer it ends the process (a finding), in the replay test it fails.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pushlab::fuzz {

using FuzzEntry = void (*)(std::string_view bytes);

struct FuzzTarget {
  std::string name;  // tests/fuzz/corpus/<name>, tests/fuzz/regressions/<name>
  FuzzEntry entry = nullptr;
};

// Every target linked into this program, in registration order.
std::vector<FuzzTarget>& fuzz_targets();

struct FuzzRegistration {
  FuzzRegistration(const char* name, FuzzEntry entry) {
    fuzz_targets().push_back({name, entry});
  }
};

// Runs one input: the InputError or SettingError message the reader
// answered with, or none when it accepted the bytes.
std::optional<std::string> run_fuzz_input(FuzzEntry entry,
                                          std::string_view bytes);

// The bytes as file `name` of this process's own scratch directory (made on
// first use, removed at exit); returns its path.
std::string write_fuzz_file(const std::string& name, std::string_view bytes);
// That directory, for readers that take a session directory.
const std::string& fuzz_dir();

}  // namespace pushlab::fuzz

// PUSHLAB_FUZZ_TARGET(name) { ...body reading `bytes`... }
#ifdef PUSHLAB_LIBFUZZER
#define PUSHLAB_FUZZ_TARGET(name)                                     \
  static void pushlab_fuzz_entry(std::string_view bytes);             \
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data,     \
                                        std::size_t size) {           \
    pushlab::fuzz::run_fuzz_input(                                    \
        pushlab_fuzz_entry,                                           \
        std::string_view(reinterpret_cast<const char*>(data), size)); \
    return 0;                                                         \
  }                                                                   \
  static void pushlab_fuzz_entry(std::string_view bytes)
#else
#define PUSHLAB_FUZZ_TARGET(name)                                         \
  static void pushlab_fuzz_entry(std::string_view bytes);                 \
  static const pushlab::fuzz::FuzzRegistration pushlab_fuzz_registration( \
      #name, pushlab_fuzz_entry);                                         \
  static void pushlab_fuzz_entry(std::string_view bytes)
#endif
