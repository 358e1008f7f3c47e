// Outputs that survive a crash and never overwrite an input (issue 19): an
// output directory is, contains or lies inside an input -> exit 2 with the
// input untouched; OutputDir puts a whole new directory in place at once, so
// a kill -9 or a full disk leaves the previous result byte for byte.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <map>
#include <regex>
#include <thread>

#include "pushlab/io/output_apart.h"
#include "pushlab/io/output_dir.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

// Entries of `parent` whose name starts with `prefix`.
std::vector<std::string> named(const fs::path& parent,
                               const std::string& prefix) {
  std::vector<std::string> found;
  for (const auto& e : fs::directory_iterator(parent)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) == 0) found.push_back(name);
  }
  return found;
}

// A pid no process has: a child that has exited and been reaped.
pid_t dead_pid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  ::waitpid(pid, nullptr, 0);
  return pid;
}

TEST(OutputDir, NewDirectoryAppearsWholeOnCommitOnly) {
  const fs::path root = test::fresh_dir("output-dir-new");
  const fs::path out = root / "out";
  {
    OutputDir dir(out);
    dir.write_text("a.csv", "a\n1\n");
    dir.write_text("sub/b.csv", "b\n2\n");
    EXPECT_FALSE(fs::exists(out));  // nothing under the final name yet
    dir.commit();
  }
  const std::map<std::string, std::string> expected{{"a.csv", "a\n1\n"},
                                                    {"sub/b.csv", "b\n2\n"}};
  EXPECT_EQ(test::snapshot(out), expected);
  EXPECT_EQ(named(root, "."), std::vector<std::string>{});
}

TEST(OutputDir, ReplacesThePreviousResultKeepingFilesItDoesNotWrite) {
  const fs::path root = test::fresh_dir("output-dir-replace");
  const fs::path out = root / "out";
  test::write_text(out / "a.csv", "old a\n");
  test::write_text(out / "notes.txt", "mine\n");
  test::write_text(out / "sub/c.csv", "old c\n");
  {
    OutputDir dir(out);
    dir.write_text("a.csv", "new a\n");
    dir.write_text("sub/b.csv", "new b\n");
    dir.commit();
  }
  const std::map<std::string, std::string> expected{{"a.csv", "new a\n"},
                                                    {"notes.txt", "mine\n"},
                                                    {"sub/b.csv", "new b\n"},
                                                    {"sub/c.csv", "old c\n"}};
  EXPECT_EQ(test::snapshot(out), expected);
  EXPECT_EQ(named(root, "."), std::vector<std::string>{});
}

TEST(OutputDir, UncommittedLeavesThePreviousResultUntouched) {
  const fs::path root = test::fresh_dir("output-dir-uncommitted");
  const fs::path out = root / "out";
  test::write_text(out / "a.csv", "old a\n");
  {
    OutputDir dir(out);
    dir.write_text("a.csv", "new a\n");
  }
  EXPECT_EQ(test::snapshot(out),
            (std::map<std::string, std::string>{{"a.csv", "old a\n"}}));
  EXPECT_EQ(named(root, "."), std::vector<std::string>{});
}

TEST(OutputDir, NextRunRecoversWhatAKilledRunLeftBesideIt) {
  const fs::path root = test::fresh_dir("output-dir-recover");
  const fs::path out = root / "out";
  const pid_t dead = dead_pid();
  // Killed between the fallback's two renames: no out, the previous result
  // under the old name, the new one staged.
  const fs::path old = root / (".out.pushlab-old-" + std::to_string(dead));
  const fs::path staged = root / (".out.pushlab-new-" + std::to_string(dead));
  test::write_text(old / "a.csv", "previous\n");
  test::write_text(staged / "a.csv", "half\n");
  {
    OutputDir dir(out);
    EXPECT_EQ(test::snapshot(out),
              (std::map<std::string, std::string>{{"a.csv", "previous\n"}}));
    EXPECT_FALSE(fs::exists(old));
    EXPECT_FALSE(fs::exists(staged));
  }
  // A run still alive keeps its staging.
  const fs::path alive =
      root / (".out.pushlab-new-" + std::to_string(::getppid()));
  fs::create_directories(alive);
  { OutputDir dir(out); }
  EXPECT_TRUE(fs::exists(alive));
}

TEST(OutputApart, IsInsideOrContainingAnInputIsRefusedSymlinksFollowed) {
  const fs::path root = test::fresh_dir("output-apart");
  test::write_text(root / "s1/session.yaml", "x\n");
  fs::create_directory_symlink(root / "s1", root / "link");
  const auto message = [](const fs::path& out, const fs::path& in) {
    try {
      check_output_apart(out, {in});
    } catch (const OutputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message(root / "s1", root / "s1").find("is the input"),
            std::string::npos);
  EXPECT_NE(message(root / "link/", root / "s1").find("is the input"),
            std::string::npos);
  EXPECT_NE(message(root / "s1/out", root / "s1").find("lies inside"),
            std::string::npos);
  EXPECT_NE(message(root, root / "link").find("contains the input"),
            std::string::npos);
  EXPECT_NE(message(root / "s1", root / "s1/session.yaml").find("contains"),
            std::string::npos);
  EXPECT_EQ(message(root / "s10", root / "s1"), "accepted");
  EXPECT_EQ(message(root / "out", root / "s1/session.yaml"), "accepted");
}

// A table command given its table's folder as -o: exit 2 naming both, the
// folder byte for byte as it was.
TEST(OutputApart, TableCommandsRefuseTheirTablesFolder) {
  const fs::path dir = test::fresh_dir("output-apart-tables");
  test::write_text(dir / "pushes.csv", "session,push_id,theta_deg\ns,0,0\n");
  const auto before = test::snapshot(dir);
  const std::string table = test::q(dir / "pushes.csv");
  for (const std::string& command :
       {" reward-map " + table + " --manipulation yaw -o " + test::q(dir),
        " fit " + table + " -o " + test::q(dir),
        " covariance " + table + " --manipulation yaw -o " + test::q(dir),
        " simulate train " + table + " -o " + test::q(dir)}) {
    SCOPED_TRACE(command);
    const test::RunResult r = test::run(test::pushlab() + command);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("the input " + (dir / "pushes.csv").string()),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("the output directory"), std::string::npos);
    EXPECT_EQ(test::snapshot(dir), before);
  }
}

TEST(OutputApart, BatchReportInsideASessionRootIsRefused) {
  const fs::path root = test::fresh_dir("output-apart-batch");
  test::write_text(root / "archive/s1/session.yaml", "name: s1\n");
  const auto before = test::snapshot(root);
  const test::RunResult r =
      test::run(test::pushlab() + " batch " + test::q(root / "archive") +
                " -o " + test::q(root / "archive/s1/report"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(
      r.output.find("lies inside the input " + (root / "archive").string()),
      std::string::npos)
      << r.output;
  EXPECT_EQ(test::snapshot(root), before);
  EXPECT_FALSE(fs::exists(root / "archive/s1/report"));
}

fs::path short_session() {
  return test::generated_session(
      "harden-mdir",
      "multi-direction --pushes 2 --resolution 320x240 --duration-scale 0.5");
}

// A copy of the shared session that a test may (wrongly) write into.
fs::path own_session(const std::string& name) {
  const fs::path dir = test::fresh_dir(name);
  fs::copy(short_session(), dir / "s1", fs::copy_options::recursive);
  return dir / "s1";
}

TEST(OutputApart, ExtractIntoItsSessionOrBelowItIsRefused) {
  const fs::path s1 = own_session("output-apart-extract");
  const auto before = test::snapshot(s1);
  for (const fs::path& out : {s1, s1 / "extract"}) {
    const test::RunResult r = test::run(test::pushlab() + " extract " +
                                        test::q(s1) + " -o " + test::q(out));
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(out.string() + ": the output directory"),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("the input " + s1.string()), std::string::npos);
    EXPECT_EQ(test::snapshot(s1), before);
  }
  EXPECT_FALSE(fs::exists(s1 / "extract"));
}

// Polls until `ready` or the process ended; true when `ready` came first.
bool wait_for(pid_t pid, const std::function<bool()>& ready) {
  for (int k = 0; k < 60000; ++k) {
    if (ready()) return true;
    if (!test::running(pid)) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

TEST(OutputDir, KilledExtractLeavesThePreviousResultByteForByte) {
  const fs::path root = test::fresh_dir("output-dir-kill");
  const fs::path out = root / "out";
  const std::string extract =
      test::pushlab() + " extract " + test::q(short_session()) + " -q -j 1";
  // The previous result differs from what the killed runs compute (another
  // slip threshold), so that any of their bytes in it would show.
  ASSERT_EQ(test::run(extract + " --slip-pk4 0.5 -o " + test::q(out)).exit_code,
            0);
  const auto previous = test::snapshot(out);
  const auto staged = [&root](const std::string& file) {
    return [&root, file] {
      for (const std::string& name : named(root, ".out.pushlab-new-")) {
        if (fs::exists(root / name / file)) return true;
      }
      return false;
    };
  };
  auto started = std::chrono::steady_clock::now();
  const auto after = [&started](double seconds) {
    return [&started, seconds] {
      return std::chrono::steady_clock::now() - started >
             std::chrono::duration<double>(seconds);
    };
  };
  const std::vector<std::pair<std::string, std::function<bool()>>> points{
      {"after 0.2 s", after(0.2)},
      {"track.csv staged", staged("track.csv")},
      {"signals.csv staged", staged("signals.csv")},
  };
  for (const auto& [when, ready] : points) {
    SCOPED_TRACE(when);
    started = std::chrono::steady_clock::now();
    const pid_t pid =
        test::spawn(extract + " -o " + test::q(out) + " >/dev/null 2>&1");
    const bool in_time = wait_for(pid, ready);
    EXPECT_TRUE(test::kill_group(pid) && in_time) << "ran to its end";
    EXPECT_EQ(test::snapshot(out), previous);
  }
  // The next run completes, with its own result, and clears what the
  // killed ones left beside the output.
  ASSERT_EQ(test::run(extract + " -o " + test::q(out)).exit_code, 0);
  const auto result = test::snapshot(out);
  EXPECT_EQ(result.size(), previous.size());
  EXPECT_EQ(result.at("track.csv"), previous.at("track.csv"));
  EXPECT_NE(result.at("provenance.json"), previous.at("provenance.json"));
  EXPECT_EQ(named(root, "."), std::vector<std::string>{});
}

TEST(OutputDir, FullDiskIsExitTwoWithThePreviousResultIntact) {
  const fs::path root = test::fresh_dir("output-dir-full");
  const fs::path out = root / "out";
  const std::string extract = test::pushlab() + " extract " +
                              test::q(short_session()) + " -q -j 1 -o " +
                              test::q(out);
  ASSERT_EQ(test::run(extract + " --slip-pk4 0.5").exit_code, 0);
  const auto previous = test::snapshot(out);
  ASSERT_GT(previous.at("track.csv").size(), 100000u);
  // Files of at most 100 x 512 bytes (dash's ulimit unit): track.csv cannot
  // be written. SIGXFSZ ignored: the write fails with EFBIG instead.
  const test::RunResult r =
      test::run("ulimit -f 100; trap '' XFSZ; " + extract);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find((out / "track.csv").string() +
                          ": cannot write (File too large); nothing replaced"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(test::snapshot(out), previous);
  EXPECT_EQ(named(root, "."), std::vector<std::string>{});
}

// A figure that cannot be written whole (cv::imwrite once left it cut and
// reported success: exit 0 with half a signals.png). A session whose tables
// fit in 200 x 512 bytes and whose signals.png (~300 kB) does not.
TEST(OutputDir,
     FullDiskWhileWritingAFigureIsExitTwoWithThePreviousResultIntact) {
  const fs::path session = test::generated_session(
      "harden-figure",
      "multi-distance --pushes 1 --duration-scale 0.3 --fps 5 --resolution "
      "320x240 --seed 1");
  const fs::path root = test::fresh_dir("output-dir-figure-full");
  const fs::path out = root / "out";
  const std::string extract = test::pushlab() + " extract " + test::q(session) +
                              " -q -j 1 --plots -o " + test::q(out);
  ASSERT_EQ(test::run(extract + " --slip-pk4 0.5").exit_code, 0);
  const auto previous = test::snapshot(out);
  ASSERT_GT(previous.at("signals.png").size(), 102400u);
  ASSERT_LT(previous.at("series.csv").size(), 102400u);
  const test::RunResult r =
      test::run("ulimit -f 200; trap '' XFSZ; " + extract);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("error: " + (out / "signals.png").string() +
                          ": cannot write (File too large); nothing replaced"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(test::snapshot(out), previous);
  EXPECT_EQ(named(root, "."), std::vector<std::string>{});
}

// import writes a frame per image message, once through cv::imwrite (PNG:
// libpng's own "Write Error" and a message naming no file; JPEG bytes: an
// unclosed stream, whose last bytes were not checked). A raw-image bag (PNG
// frames of ~20 kB) into 30 x 512 bytes: the first frame cannot be written
// whole, and the message names it and why.
TEST(OutputDir, FullDiskWhileImportingFramesIsExitTwoWithThePreviousIntact) {
  const fs::path session = test::generated_session(
      "harden-import-bag",
      "repeatability --pushes 1 --duration-scale 0.3 --fps 5 --resolution "
      "320x240 --seed 1 --format bag");
  const fs::path root = test::fresh_dir("output-dir-import-full");
  const fs::path out = root / "out";
  const std::string import = test::pushlab() + " import " +
                             test::q(session / "session.bag") + " -q -o " +
                             test::q(out);
  ASSERT_EQ(test::run(import).exit_code, 0);
  const auto previous = test::snapshot(out);
  ASSERT_GT(previous.at("frames/000000.png").size(), 15360u);
  const test::RunResult r = test::run("ulimit -f 30; trap '' XFSZ; " + import);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("error: " + (out / "frames/000000.png").string() +
                          ": cannot write (File too large); nothing replaced"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(test::snapshot(out), previous);
  EXPECT_EQ(named(root, "."), std::vector<std::string>{});
}

// A figure of any command that cannot be written whole names the file as
// OUT has it, not the staging directory it was written into (fit's
// figures once said `.out.pushlab-new-PID/...`), and replaces nothing.
TEST(OutputDir, FullDiskWhileFitWritesAFigureNamesTheFinalPath) {
  const fs::path root = test::fresh_dir("output-dir-fit-full");
  const fs::path table = root / "table";
  ASSERT_EQ(test::run(test::pushlab() +
                      " synth multi-distance --seed 3 "
                      "--table-only -q -o " +
                      test::q(table))
                .exit_code,
            0);
  const fs::path out = root / "out";
  const std::string fit = test::pushlab() + " fit " +
                          test::q(table / "pushes.csv") + " -q -o " +
                          test::q(out);
  ASSERT_EQ(test::run(fit).exit_code, 0);
  const auto previous = test::snapshot(out);
  ASSERT_LT(previous.at("fits.csv").size(), 20480u);
  ASSERT_GT(previous.at("distance_pk1.png").size(), 20480u);
  const test::RunResult r = test::run("ulimit -f 40; trap '' XFSZ; " + fit);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  const std::regex message("error: " + out.string() +
                           "/[a-z0-9_]+\\.png: cannot write \\(File too "
                           "large\\); nothing replaced");
  EXPECT_TRUE(std::regex_search(r.output, message)) << r.output;
  EXPECT_EQ(r.output.find("pushlab-new"), std::string::npos) << r.output;
  EXPECT_EQ(test::snapshot(out), previous);
  EXPECT_EQ(named(root, "."), std::vector<std::string>{});
}

}  // namespace
}  // namespace pushlab
