// Inputs built to exhaust memory (issue 19, resource limits): a CSV row of
// 10^7 cells and YAML bombs (aliases nested ten deep, brackets nested 10^5
// deep) are exit 2 with a message, not an allocation failure or a hang.
#include <gtest/gtest.h>

#include <string>

#include "test_support.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

std::string repeated(const std::string& text, size_t n) {
  std::string out;
  out.reserve(text.size() * n);
  for (size_t i = 0; i < n; ++i) out += text;
  return out;
}

// x0 .. x9, each a list of ten of the one before: x9 stands for 10^10
// strings if its aliases were copied.
std::string alias_bomb(const std::string& indent) {
  std::string yaml;
  for (int i = 0; i < 10; ++i) {
    yaml +=
        indent + "x" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) {
      yaml += (k ? "," : "") +
              (i == 0 ? std::string("\"x\"") : "*a" + std::to_string(i - 1));
    }
    yaml += "]\n";
  }
  return yaml;
}

TEST(ResourceLimits, CsvRowOfTenMillionCellsIsExitTwo) {
  const fs::path dir = test::fresh_dir("limits-csv");
  test::write_text(dir / "pushes.csv", "session,push_id,pk1\ns,0" +
                                           repeated(",1", 10'000'000) + "\n");
  const test::RunResult r =
      test::run(test::pushlab() + " fit " + test::q(dir / "pushes.csv") +
                " -o " + test::q(dir / "out"));
  EXPECT_EQ(r.exit_code, 2) << r.output.substr(0, 1000);
  EXPECT_NE(r.output.find((dir / "pushes.csv").string() +
                          ":2: more than 100000 cells in one row; expected a "
                          "CSV table of at most 100000 columns"),
            std::string::npos)
      << r.output.substr(0, 1000);
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(ResourceLimits, CsvHeaderOfTenMillionColumnsIsExitTwo) {
  const fs::path dir = test::fresh_dir("limits-csv-header");
  test::write_text(dir / "pushes.csv",
                   "session,push_id" + repeated(",c", 10'000'000) + "\n");
  const test::RunResult r =
      test::run(test::pushlab() + " fit " + test::q(dir / "pushes.csv") +
                " -o " + test::q(dir / "out"));
  EXPECT_EQ(r.exit_code, 2) << r.output.substr(0, 1000);
  EXPECT_NE(r.output.find((dir / "pushes.csv").string() +
                          ":1: more than 100000 cells in one row"),
            std::string::npos)
      << r.output.substr(0, 1000);
}

// The anchors sit in notes (free-form), the bomb is a key's value: the
// reader looks at its kind and size, not at its 10^10 leaves (line 11:
// yaml-cpp marks the alias target, x9).
TEST(ResourceLimits, YamlAliasBombIsExitTwoNamingTheKey) {
  const fs::path dir = test::fresh_dir("limits-yaml-bomb");
  test::write_text(dir / "session.yaml", "notes:\n" + alias_bomb("  ") +
                                             "pushlab_session: 1\nname: *a9\n");
  const test::RunResult r =
      test::run(test::pushlab() + " info " + test::q(dir));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find((dir / "session.yaml").string() +
                          ": key 'name': expected a non-empty string, got a "
                          "list (line 11)"),
            std::string::npos)
      << r.output;
}

TEST(ResourceLimits, YamlNestedAHundredThousandDeepIsExitTwo) {
  const fs::path dir = test::fresh_dir("limits-yaml-deep");
  test::write_text(dir / "session.yaml", "pushlab_session: 1\nexpected_axis: " +
                                             repeated("[", 100'000) +
                                             repeated("]", 100'000) + "\n");
  const test::RunResult r =
      test::run(test::pushlab() + " info " + test::q(dir));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  // yaml-cpp stops at its depth limit (500 levels), which it calls "bad
  // file"; the message says what was wrong.
  EXPECT_NE(r.output.find((dir / "session.yaml").string() +
                          ":2: YAML nested 500 levels deep; expected plain "
                          "keys, values and lists"),
            std::string::npos)
      << r.output;
  // The same for a model file.
  test::write_text(dir / "model.yaml",
                   "push: " + repeated("[", 100'000) + "\n");
  const test::RunResult m =
      test::run(test::pushlab() + " model " + test::q(dir / "model.yaml"));
  EXPECT_EQ(m.exit_code, 2) << m.output;
  EXPECT_NE(m.output.find("model.yaml:2: YAML nested 500 levels deep"),
            std::string::npos)
      << m.output;
}

}  // namespace
}  // namespace pushlab
