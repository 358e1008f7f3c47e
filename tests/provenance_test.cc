// lib/io/provenance: the fields of provenance.json (version, command line,
// inputs with size and SHA-256, options, wall time) against values known
// independently (the build's version, published SHA-256 test vectors), and
// that everything but the wall time is a function of the inputs.
#include "pushlab/io/provenance.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

namespace pushlab {
namespace {

namespace fs = std::filesystem;

// FIPS 180-2 / NIST test vectors.
constexpr const char* kSha256Abc =
    "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad";
constexpr const char* kSha256Empty =
    "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855";
constexpr const char* kSha256MillionA =
    "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0";

class ProvenanceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("pushlab_provenance_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& bytes) {
    const fs::path path = dir_ / name;
    std::ofstream(path, std::ios::binary) << bytes;
    return path.string();
  }

  fs::path dir_;
};

// The fields that do not depend on when the object was made.
nlohmann::json without_time(nlohmann::json j) {
  j.erase("wall_time_s");
  return j;
}

TEST_F(ProvenanceTest, RecordsVersionAndCommandLine) {
  const Provenance provenance("extract",
                              {"pushlab", "extract", "session", "-o", "out"});
  const nlohmann::json j = provenance.to_json();
  EXPECT_EQ(j.at("pushlab_version"), PUSHLAB_TEST_VERSION);
  EXPECT_EQ(j.at("git_revision"), PUSHLAB_TEST_GIT_REVISION);
  EXPECT_EQ(j.at("command"), "extract");
  EXPECT_EQ(j.at("argv"), nlohmann::json::array(
                              {"pushlab", "extract", "session", "-o", "out"}));
  EXPECT_EQ(j.at("inputs"), nlohmann::json::array());
  EXPECT_EQ(j.at("options"), nlohmann::json::object());
  EXPECT_FALSE(j.contains("extra"));  // written only when there is some
  EXPECT_TRUE(j.at("wall_time_s").is_number());
}

TEST_F(ProvenanceTest, InputsHaveSizeAndSha256) {
  const std::string abc = write("abc.txt", "abc");
  const std::string empty = write("empty.txt", "");
  const std::string million = write("million.txt", std::string(1000000, 'a'));
  Provenance provenance("fit", {"pushlab", "fit"});
  provenance.add_input(abc);
  provenance.add_input(empty);
  provenance.add_input(million);
  const nlohmann::json inputs = provenance.to_json().at("inputs");
  ASSERT_EQ(inputs.size(), 3u);
  EXPECT_EQ(inputs[0].at("path"), abc);
  EXPECT_EQ(inputs[0].at("size"), 3);
  EXPECT_EQ(inputs[0].at("sha256"), kSha256Abc);
  EXPECT_EQ(inputs[1].at("path"), empty);
  EXPECT_EQ(inputs[1].at("size"), 0);
  EXPECT_EQ(inputs[1].at("sha256"), kSha256Empty);
  EXPECT_EQ(inputs[2].at("size"), 1000000);
  EXPECT_EQ(inputs[2].at("sha256"), kSha256MillionA);
}

TEST_F(ProvenanceTest, RecordsOptionsAndExtras) {
  Provenance provenance("batch", {"pushlab", "batch"});
  provenance.set_option("jobs", 2);
  provenance.set_option("refine", true);
  provenance.set_option("model", "rigid");
  provenance.set_option("jobs", 3);  // the last value set wins
  provenance.set_extra("extract", {{"session", "a"}});
  const nlohmann::json j = provenance.to_json();
  EXPECT_EQ(
      j.at("options"),
      nlohmann::json({{"jobs", 3}, {"refine", true}, {"model", "rigid"}}));
  EXPECT_EQ(j.at("extra"), nlohmann::json({{"extract", {{"session", "a"}}}}));
}

TEST_F(ProvenanceTest, WallTimeCountsFromConstruction) {
  const Provenance provenance("synth", {"pushlab", "synth"});
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const double wall_s = provenance.to_json().at("wall_time_s");
  EXPECT_GE(wall_s, 0.05);
  EXPECT_LT(wall_s, 60.0);
}

TEST_F(ProvenanceTest, DeterministicButForTheTime) {
  const std::string input = write("input.csv", "t,x\n0,1\n");
  auto make = [&] {
    Provenance provenance("extract", {"pushlab", "extract", input});
    provenance.add_input(input);
    provenance.set_option("fps", 30.0);
    return provenance;
  };
  const Provenance first = make();
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const Provenance second = make();
  EXPECT_EQ(without_time(first.to_json()), without_time(second.to_json()));
  EXPECT_EQ(first.input_key(), second.input_key());
  // dump() is the JSON, indented, with a final newline.
  const std::string dump = first.dump();
  ASSERT_FALSE(dump.empty());
  EXPECT_EQ(dump.back(), '\n');
  EXPECT_EQ(without_time(nlohmann::json::parse(dump)),
            without_time(first.to_json()));
  EXPECT_NE(dump.find("\n  \"command\": \"extract\""), std::string::npos);
}

TEST_F(ProvenanceTest, InputKeyFollowsContentOptionsAndCommand) {
  const std::string input = write("input.csv", "abc");
  Provenance base("extract", {"pushlab", "extract"});
  base.add_input(input);
  const std::string key = base.input_key();
  EXPECT_EQ(key.size(), 64u);
  EXPECT_EQ(key.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_EQ(base.to_json().at("input_key"), key);

  // The argv is not part of the key, the command is.
  Provenance other_argv("extract", {"pushlab", "extract", "--verbose"});
  other_argv.add_input(input);
  EXPECT_EQ(other_argv.input_key(), key);
  Provenance other_command("fit", {"pushlab", "extract"});
  other_command.add_input(input);
  EXPECT_NE(other_command.input_key(), key);

  Provenance with_option("extract", {"pushlab", "extract"});
  with_option.add_input(input);
  with_option.set_option("jobs", 1);
  EXPECT_NE(with_option.input_key(), key);

  write("input.csv", "abd");
  Provenance changed("extract", {"pushlab", "extract"});
  changed.add_input(input);
  EXPECT_NE(changed.input_key(), key);
}

}  // namespace
}  // namespace pushlab
