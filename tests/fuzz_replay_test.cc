// The fuzz targets of tests/fuzz replayed without libFuzzer, in the regular
// build: every seed of tests/fuzz/corpus/<target>/ must be read (these are
// valid files from generated sessions and real recordings), and every input
// a fuzzer once crashed on, tests/fuzz/regressions/<target>/NAME, must be
// answered with an InputError whose message holds the text of NAME.expect
// (e.g. the key or line it names). A crash, another exception or a sanitizer
// report (in the ASan build) fails the test.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fuzz/fuzz_target.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

std::string file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The files of a directory in name order, without the .expect files.
std::vector<fs::path> inputs_in(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.is_regular_file() && entry.path().extension() != ".expect") {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string trimmed(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) {
    text.pop_back();
  }
  return text;
}

fs::path fuzz_source_dir() { return test::source_dir() / "tests" / "fuzz"; }

TEST(FuzzReplay, EveryTargetOfTargetsCmakeIsLinkedWithItsSeeds) {
  const std::vector<fuzz::FuzzTarget>& targets = fuzz::fuzz_targets();
  EXPECT_EQ(targets.size(), 10u);
  for (const fuzz::FuzzTarget& target : targets) {
    EXPECT_FALSE(inputs_in(fuzz_source_dir() / "corpus" / target.name).empty())
        << "no seeds for " << target.name;
  }
}

TEST(FuzzReplay, EverySeedIsAccepted) {
  for (const fuzz::FuzzTarget& target : fuzz::fuzz_targets()) {
    for (const fs::path& seed :
         inputs_in(fuzz_source_dir() / "corpus" / target.name)) {
      const auto rejected =
          fuzz::run_fuzz_input(target.entry, file_bytes(seed));
      EXPECT_FALSE(rejected) << target.name << " " << seed.filename() << ": "
                             << rejected.value_or("");
    }
  }
}

TEST(FuzzReplay, EveryRegressionIsAnInputErrorNamingWhereItIs) {
  for (const fuzz::FuzzTarget& target : fuzz::fuzz_targets()) {
    for (const fs::path& input :
         inputs_in(fuzz_source_dir() / "regressions" / target.name)) {
      const fs::path expect_file = input.string() + ".expect";
      ASSERT_TRUE(fs::exists(expect_file))
          << input << " needs a .expect file (CONTRIBUTING.md, Fuzzing)";
      const std::string expected = trimmed(file_bytes(expect_file));
      const auto rejected =
          fuzz::run_fuzz_input(target.entry, file_bytes(input));
      if (expected == "accepted") {
        // Damage the reader recovers from (with a warning), e.g. a bag read
        // by scanning instead of through its damaged index.
        EXPECT_FALSE(rejected) << input << ": " << rejected.value_or("");
        continue;
      }
      ASSERT_TRUE(rejected) << input << " was accepted";
      EXPECT_NE(rejected->find(expected), std::string::npos)
          << input << ": expected the message to hold '" << expected
          << "', got: " << *rejected;
    }
  }
}

}  // namespace
}  // namespace pushlab
