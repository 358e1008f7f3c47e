// Sessions read from a bag: extract on a generated bag gives the same
// track.csv and pushes.csv as extract on the plain session of the same seed
// and start time (the same pixels: PNG frames against raw or PNG images),
// for every BiotacAll layout; `pushlab import` followed by extract gives the
// same again. The expected outputs are the plain session's, computed through
// the file readers that existed before bags.

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "pushlab/io/bag_reader.h"
#include "pushlab/io/session_manifest.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

std::string recipe(const std::string& experiment) {
  return experiment +
         " --seed 5 --pushes 2 --resolution 320x240 --duration-scale 0.3";
}

fs::path extracted(const std::string& name, const fs::path& session) {
  return test::shared_dir(
      "bag-extract", name, session.string(), [&](const fs::path& out) {
        const auto r = test::run(test::pushlab() + " extract " +
                                 test::q(session) + " -q -o " + test::q(out));
        if (r.exit_code != 0) {
          throw std::runtime_error(r.output);
        }
      });
}

// The plain twin: PNG frames at the bags' default start time.
fs::path plain(const std::string& experiment) {
  return test::generated_session(
      "bag-twin-" + experiment,
      recipe(experiment) + " --video frames --start-time 1600000000");
}

fs::path bag(const std::string& experiment, const std::string& args,
             const std::string& tag) {
  return test::generated_session("bag-" + tag + "-" + experiment,
                                 recipe(experiment) + " --format bag " + args);
}

void expect_same_outputs(const fs::path& a, const fs::path& b) {
  for (const char* file : {"track.csv", "pushes.csv", "fingers.csv"}) {
    EXPECT_EQ(test::read_text(a / file), test::read_text(b / file))
        << file << ": " << a << " vs " << b;
  }
  EXPECT_FALSE(test::read_text(a / "pushes.csv").empty());
}

// The imported session, completed with the bag session's own settings.
fs::path imported(const fs::path& bag_session, const std::string& name) {
  return test::shared_dir(
      "bag-import", name, bag_session.string(), [&](const fs::path& out) {
        const fs::path dir = out / "session";
        const auto r =
            test::run(test::pushlab() + " import " +
                      test::q(bag_session / "session.bag") +
                      " --pushes-topic /pushlab/push -q -o " + test::q(dir));
        if (r.exit_code != 0) throw std::runtime_error(r.output);
        SessionManifest m = read_session_manifest(bag_session.string());
        m.bag.reset();
        m.camera_topic.reset();
        m.video.topic.reset();
        m.biotac.topic.reset();
        m.pushes_topic.reset();
        m.camera = "camera.yaml";
        m.video.file = "frames";
        m.video.timestamps = "video_timestamps.csv";
        m.biotac.file = "biotac.csv";
        m.pushes = "pushes.csv";
        write_session_manifest((dir / "session.yaml").string(), m);
      });
}

TEST(BagSessions, RawBagEqualsItsPlainTwinAndItsImport) {
  const fs::path twin = extracted("twin-repeatability", plain("repeatability"));
  const fs::path raw_bag = bag("repeatability", "", "raw");
  const fs::path from_bag = extracted("raw-repeatability", raw_bag);
  expect_same_outputs(from_bag, twin);
  const fs::path from_import =
      extracted("import-raw", imported(raw_bag, "raw") / "session");
  expect_same_outputs(from_import, twin);
  // A bag is one input of the extraction, named once.
  const std::string provenance = test::read_text(from_bag / "provenance.json");
  EXPECT_NE(provenance.find("session.bag"), std::string::npos);
  EXPECT_EQ(provenance.find("camera.yaml"), std::string::npos);
}

TEST(BagSessions, PngAndOlderBiotacLayoutEqualThePlainTwin) {
  const fs::path twin =
      extracted("twin-multi-direction", plain("multi-direction"));
  expect_same_outputs(
      extracted("png-multi-direction",
                bag("multi-direction", "--bag-image png --bag-compression none",
                    "png")),
      twin);
  expect_same_outputs(
      extracted(
          "old-multi-direction",
          bag("multi-direction",
              "--biotac-layout no-electrodes --bag-compression bz2", "old")),
      twin);
}

TEST(BagSessions, JpegBagEqualsItsImport) {
  // JPEG frames are lossy against the twin; the import keeps their bytes.
  const fs::path jpeg = bag("multi-direction", "--bag-image jpeg", "jpeg");
  const fs::path imported_dir = imported(jpeg, "jpeg") / "session";
  EXPECT_TRUE(fs::exists(imported_dir / "frames" / "000000.jpg"));
  expect_same_outputs(extracted("import-jpeg", imported_dir),
                      extracted("jpeg-multi-direction", jpeg));
}

TEST(BagSessions, ReceiveTimesAreAnotherClockAndInfoSaysSo) {
  const fs::path raw_bag = bag("repeatability", "", "raw");
  const fs::path dir = test::fresh_dir("bag-receive");
  fs::copy(raw_bag, dir, fs::copy_options::recursive);
  std::string yaml = test::read_text(dir / "session.yaml");
  yaml.replace(yaml.find("time: header"), 12, "time: receive");
  test::write_text(dir / "session.yaml", yaml);
  const auto info = test::run(test::pushlab() + " info " + test::q(dir));
  ASSERT_EQ(info.exit_code, 0) << info.output;
  EXPECT_NE(info.output.find("stream times: receive time"), std::string::npos)
      << info.output;
  // synth's camera latency is 15-25 ms: the printed median lies there.
  const size_t at = info.output.find("/camera/image_raw: ");
  ASSERT_NE(at, std::string::npos) << info.output;
  const size_t median = info.output.find("median ", at);
  const double ms = std::stod(info.output.substr(median + 7));
  EXPECT_GT(ms, 15.0);
  EXPECT_LT(ms, 25.0);
  // The same frames on the later clock: every frame time moves by the lag.
  const auto out = test::fresh_dir("bag-receive-out");
  const auto r = test::run(test::pushlab() + " extract " + test::q(dir) +
                           " -q -o " + test::q(out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string track = test::read_text(out / "track.csv");
  const std::string header_track =
      test::read_text(extracted("raw-repeatability", raw_bag) / "track.csv");
  // track.csv: frame,t,...: the first frame's t.
  const auto first_t = [](const std::string& csv) {
    const std::string row = csv.substr(csv.find('\n') + 1);
    return std::stod(row.substr(row.find(',') + 1));
  };
  ASSERT_EQ(track.rfind("frame,t,", 0), 0u);
  const double t_receive = first_t(track);
  const double t_header = first_t(header_track);
  EXPECT_GT(t_receive - t_header, 0.015);
  EXPECT_LT(t_receive - t_header, 0.025);
}

TEST(BagSessions, MissingTopicAndUnreadableTypeAreExit2) {
  const fs::path raw_bag = bag("repeatability", "", "raw");
  const fs::path dir = test::fresh_dir("bag-bad-topic");
  fs::copy(raw_bag, dir, fs::copy_options::recursive);
  std::string yaml = test::read_text(dir / "session.yaml");
  yaml.replace(yaml.find("topic: /camera/image_raw"), 24,
               "topic: /camera/rgb/image");
  test::write_text(dir / "session.yaml", yaml);
  auto r = test::run(test::pushlab() + " info " + test::q(dir));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("no topic '/camera/rgb/image' (named by "
                          "video.topic); the bag's topics are:"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("/camera/image_raw (sensor_msgs/Image"),
            std::string::npos)
      << r.output;
  yaml.replace(yaml.find("topic: /camera/rgb/image"), 24, "topic: /rh/tactile");
  test::write_text(dir / "session.yaml", yaml);
  r = test::run(test::pushlab() + " info " + test::q(dir));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("message type sr_robot_msgs/BiotacAll cannot be "
                          "read as video"),
            std::string::npos)
      << r.output;
}

// A recorder killed mid-session: its last chunk never closed (length 0)
// and no index written. Every message of the bag's chunks is recovered.
TEST(BagSessions, CrashedRecorderBagIsReadAsFarAsItsDataGo) {
  const fs::path raw_bag =
      bag("repeatability", "--bag-compression none", "none");
  const fs::path whole = raw_bag / "session.bag";
  // python3-rosbag (an independent reader) says where the index and the
  // last chunk are.
  const auto py = test::run(
      "/usr/bin/python3 -c \"import rosbag; b = rosbag.Bag('" + whole.string() +
      "'); print(b._index_data_pos, b._chunks[-1].pos, "
      "b.get_message_count())\"");
  ASSERT_EQ(py.exit_code, 0) << py.output;
  std::istringstream fields(py.output);
  long long index_pos = 0, last_chunk = 0, messages = 0;
  fields >> index_pos >> last_chunk >> messages;
  ASSERT_GT(index_pos, last_chunk);
  std::string bytes = test::read_text(whole);
  bytes.resize(static_cast<size_t>(index_pos));
  const size_t field = bytes.find("index_pos=");
  ASSERT_LT(field, 4096u);
  std::fill_n(bytes.begin() + static_cast<long>(field) + 10, 8, '\0');
  // The chunk record: header length, header, then its data length.
  std::uint32_t header_len = 0;
  std::memcpy(&header_len, bytes.data() + last_chunk, 4);
  std::fill_n(bytes.begin() + last_chunk + 4 + header_len, 4, '\0');
  const fs::path crashed = test::fresh_dir("bag-crashed") / "session.bag";
  test::write_text(crashed, bytes);

  BagReader reader(crashed.string());
  EXPECT_TRUE(reader.summary().recovered);
  EXPECT_EQ(reader.summary().messages, messages);
  ASSERT_EQ(reader.summary().warnings.size(), 1u);
  EXPECT_NE(reader.summary().warnings[0].find("never indexed"),
            std::string::npos)
      << reader.summary().warnings[0];
  // And a session on it extracts like the intact bag.
  fs::copy(raw_bag / "session.yaml", crashed.parent_path() / "session.yaml");
  fs::copy(raw_bag / "truth", crashed.parent_path() / "truth",
           fs::copy_options::recursive);
  const auto out = test::fresh_dir("bag-crashed-out");
  const auto r =
      test::run(test::pushlab() + " extract " + test::q(crashed.parent_path()) +
                " -q -o " + test::q(out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(
      test::read_text(out / "pushes.csv"),
      test::read_text(extracted("none-repeatability", raw_bag) / "pushes.csv"));
}

// Every experiment type, both ways (the slow tier).
TEST(BagSessionsSweep, EveryExperimentTypeEqualsItsPlainTwin) {
  for (const char* experiment :
       {"multi-distance", "density", "hybrid-direction", "hybrid-distance",
        "robustness", "enhanced", "virtual-frame", "other"}) {
    SCOPED_TRACE(experiment);
    expect_same_outputs(
        extracted(std::string("raw-") + experiment, bag(experiment, "", "raw")),
        extracted(std::string("twin-") + experiment, plain(experiment)));
  }
}

}  // namespace
}  // namespace pushlab
