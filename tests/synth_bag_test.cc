// Generated sessions as ROS bags (pushlab synth --format bag): each bag holds
// the streams of the plain session of the same seed, read back with pushlab's
// bag reader and with Debian's python3-rosbag (an independent reader). The
// expected values come from the plain session's own files: its PNG frames,
// biotac.csv, pushes.csv and camera.yaml.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "pushlab/io/bag_reader.h"
#include "pushlab/io/camera_model.h"
#include "pushlab/io/csv_reader.h"
#include "pushlab/io/ros_message.h"
#include "pushlab/io/ros_msg_definition.h"
#include "pushlab/io/session_manifest.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

// multi-direction yaw: a spring finger, so pushes carry spring_disp_mm.
const std::string kRecipe =
    "multi-direction --seed 3 --pushes 2 --resolution 320x240 "
    "--duration-scale 0.3";
constexpr long long kStartNs = 1600000000000000000LL;  // bags' default

fs::path plain_session() {
  return test::generated_session("bag-plain", kRecipe + " --video frames");
}

// A plain session at the bags' start time: its truth/ and pushes.csv are the
// bags' own.
fs::path plain_session_at_bag_start() {
  return test::generated_session("bag-plain-epoch",
                                 kRecipe + " --start-time 1600000000");
}

struct BagCase {
  const char* name;
  const char* args;
  const char* compression;
  const char* image;  // raw | png | jpeg
  bool electrodes;
  bool push_topic;
};

const BagCase kCases[] = {
    {"lz4", "", "lz4", "raw", true, true},
    {"bz2-no-electrodes", "--bag-compression bz2 --biotac-layout no-electrodes",
     "bz2", "raw", false, true},
    {"none-png-csv", "--bag-compression none --bag-image png --bag-pushes csv",
     "none", "png", true, false},
    {"jpeg", "--bag-image jpeg", "lz4", "jpeg", true, true},
};

fs::path bag_session(const BagCase& c) {
  return test::generated_session(std::string("bag-") + c.name,
                                 kRecipe + " --format bag " + c.args);
}

std::string image_topic(const BagCase& c) {
  return std::string(c.image) == "raw" ? "/camera/image_raw"
                                       : "/camera/image_raw/compressed";
}

// What a plain session's files hold.
struct Plain {
  CsvTable frames;  // truth/frames.csv: frame, t
  CsvTable biotac;
  CsvTable pushes;
  CameraModel camera;
  fs::path dir;
};

const Plain& plain() {
  static const Plain p = [] {
    const fs::path dir = plain_session();
    return Plain{read_csv((dir / "truth/frames.csv").string()),
                 read_csv((dir / "biotac.csv").string()),
                 read_csv((dir / "pushes.csv").string()),
                 read_camera_model((dir / "camera.yaml").string()), dir};
  }();
  return p;
}

// Seconds after the bags' start, from a stamp.
double since_start(long long ns) { return (ns - kStartNs) * 1e-9; }

// Every message of a topic, decoded by its stored definition.
template <typename Visit>
long long for_each_message(BagReader& reader, const std::string& topic,
                           Visit visit) {
  const BagConnection* c = reader.connections(topic).at(0);
  const RosMsgDefinition def(c->datatype, c->message_definition, topic);
  auto cursor = reader.messages({topic});
  BagMessage m;
  long long n = 0;
  while (cursor->next(m)) {
    visit(n++, decode_ros_message(def, m.data, m.size, topic), m.receive_ns);
  }
  return n;
}

TEST(SynthBag, TopicsTypesAndCountsAreThePlainSessions) {
  const Plain& p = plain();
  const auto frame_count = static_cast<long long>(p.frames.rows.size());
  ASSERT_GT(frame_count, 100);
  EXPECT_EQ(std::distance(fs::directory_iterator(p.dir / "frames"),
                          fs::directory_iterator()),
            frame_count);
  for (const BagCase& c : kCases) {
    SCOPED_TRACE(c.name);
    const fs::path dir = bag_session(c);
    const BagReader reader((dir / "session.bag").string());
    const BagSummary& s = reader.summary();
    EXPECT_FALSE(s.recovered);
    // genmsg's sums (the no-electrodes one from genmsg's compute_md5).
    struct Expected {
      std::string topic, type, md5;
      long long messages;
    };
    std::vector<Expected> expected{
        {"/camera/camera_info", "sensor_msgs/CameraInfo",
         "c9a58c1b0b154e0e6da7578cb991d214", frame_count},
        {image_topic(c),
         std::string(c.image) == "raw" ? "sensor_msgs/Image"
                                       : "sensor_msgs/CompressedImage",
         std::string(c.image) == "raw" ? "060021388200f6f0f447d0fcd9c64743"
                                       : "8f7a12909da2c9d3332d540a0977563f",
         frame_count},
        {"/rh/tactile", "sr_robot_msgs/BiotacAll",
         c.electrodes ? "e27dd065f854b80a2d092dd322ddfd40"
                      : "041145aff4cad644e57d22c3a1ad1636",
         static_cast<long long>(p.biotac.rows.size())},
    };
    if (c.push_topic) {
      expected.insert(expected.begin() + 2,
                      {"/pushlab/push", "pushlab_msgs/PushCommand",
                       "0471827763b192532a2ad9404635df22",
                       static_cast<long long>(p.pushes.rows.size())});
    }
    ASSERT_EQ(s.topics.size(), expected.size());
    for (size_t i = 0; i < expected.size(); ++i) {
      EXPECT_EQ(s.topics[i].topic, expected[i].topic);
      EXPECT_EQ(s.topics[i].datatype, expected[i].type);
      EXPECT_EQ(s.topics[i].md5sum, expected[i].md5) << expected[i].topic;
      EXPECT_EQ(s.topics[i].messages, expected[i].messages)
          << expected[i].topic;
      EXPECT_EQ(s.topics[i].connections, 1);
    }
    ASSERT_EQ(s.compression.size(), 1u);
    EXPECT_EQ(s.compression.begin()->first, c.compression);
    EXPECT_GT(s.chunks, 1);  // 768 KiB chunks

    const SessionManifest m = read_session_manifest(dir.string());
    ASSERT_TRUE(m.bag);
    EXPECT_EQ(m.bag->file, "session.bag");
    EXPECT_EQ(m.bag->time, "header");
    EXPECT_EQ(m.camera_topic, "/camera/camera_info");
    EXPECT_EQ(m.video.topic, image_topic(c));
    EXPECT_EQ(m.biotac.topic, "/rh/tactile");
    EXPECT_EQ(m.biotac.fingers,
              (std::vector<std::string>{"ff", "mf", "rf", "lf", "th"}));
    EXPECT_EQ(m.pushes_topic.has_value(), c.push_topic);
    EXPECT_EQ(fs::exists(dir / "pushes.csv"), !c.push_topic);
    EXPECT_FALSE(fs::exists(dir / "camera.yaml"));
    EXPECT_FALSE(fs::exists(dir / "biotac.csv"));
  }
}

// PSNR of two 8-bit images, dB.
double psnr(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  diff.convertTo(diff, CV_64F);
  const double mse = cv::mean(diff.mul(diff))[0];
  return 10 * std::log10(255.0 * 255.0 / mse);
}

TEST(SynthBag, FramesAreThePlainSessionsPixelsAtItsTimes) {
  const Plain& p = plain();
  for (const BagCase& c : kCases) {
    SCOPED_TRACE(c.name);
    BagReader reader((bag_session(c) / "session.bag").string());
    std::vector<long long> image_receive;
    const long long n = for_each_message(
        reader, image_topic(c),
        [&](long long i, const RosValue& v, long long receive_ns) {
          const long long stamp = v["header"]["stamp"].nanoseconds();
          EXPECT_NEAR(since_start(stamp), p.frames.number(i, 1), 1e-6) << i;
          // The camera's latency: 15 to 25 ms.
          EXPECT_GE(receive_ns - stamp, 15000000) << i;
          EXPECT_LE(receive_ns - stamp, 25000000) << i;
          image_receive.push_back(receive_ns);
          const cv::Mat png = cv::imread(
              (p.dir / cv::format("frames/frame_%06lld.png", i)).string(),
              cv::IMREAD_UNCHANGED);
          ASSERT_EQ(png.type(), CV_8UC1);
          cv::Mat image;
          if (std::string(c.image) == "raw") {
            EXPECT_EQ(v["encoding"].text(), "mono8");
            EXPECT_EQ(v["step"].integer(), png.cols);
            image = cv::Mat(static_cast<int>(v["height"].integer()),
                            static_cast<int>(v["width"].integer()), CV_8UC1,
                            const_cast<std::uint8_t*>(v["data"].data()))
                        .clone();
          } else {
            EXPECT_EQ(v["format"].text(), c.image);
            const cv::Mat bytes(1, static_cast<int>(v["data"].size()), CV_8UC1,
                                const_cast<std::uint8_t*>(v["data"].data()));
            image = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
          }
          ASSERT_EQ(image.size(), png.size()) << i;
          if (std::string(c.image) == "jpeg") {
            EXPECT_GT(psnr(image, png), 40.0) << i;  // quality 95
          } else {
            EXPECT_EQ(cv::countNonZero(image != png), 0) << i;
          }
        });
    EXPECT_EQ(n, static_cast<long long>(p.frames.rows.size()));
    // camera_info: the calibration, with every frame and its header.
    const cv::Matx33d& k = p.camera.camera_matrix;
    for_each_message(
        reader, "/camera/camera_info",
        [&](long long i, const RosValue& v, long long receive_ns) {
          EXPECT_NEAR(since_start(v["header"]["stamp"].nanoseconds()),
                      p.frames.number(i, 1), 1e-6);
          EXPECT_EQ(receive_ns, image_receive.at(i) + 100000);
          EXPECT_EQ(v["width"].integer(), p.camera.width);
          EXPECT_EQ(v["distortion_model"].text(), "plumb_bob");
          ASSERT_EQ(v["D"].size(), p.camera.distortion.size());
          for (size_t j = 0; j < p.camera.distortion.size(); ++j) {
            EXPECT_NEAR(v["D"].number_at(j), p.camera.distortion[j], 1e-12);
          }
          for (int j = 0; j < 9; ++j) {
            EXPECT_NEAR(v["K"].number_at(j), k.val[j], 1e-9) << j;
          }
        });
  }
}

TEST(SynthBag, TactilePdcIsThePlainBiotacLog) {
  const Plain& p = plain();
  const std::vector<std::string> fingers{"ff", "mf", "rf", "lf", "th"};
  std::vector<int> columns;
  for (const auto& f : fingers) {
    columns.push_back(p.biotac.require_column(f + "_pdc"));
  }
  for (const BagCase& c : kCases) {
    SCOPED_TRACE(c.name);
    BagReader reader((bag_session(c) / "session.bag").string());
    const long long n = for_each_message(
        reader, "/rh/tactile",
        [&](long long j, const RosValue& v, long long receive_ns) {
          const long long stamp = v["header"]["stamp"].nanoseconds();
          EXPECT_NEAR(since_start(stamp), p.biotac.number(j, 0), 1e-6) << j;
          EXPECT_GE(receive_ns - stamp, 1000000) << j;
          EXPECT_LE(receive_ns - stamp, 3000000) << j;
          EXPECT_EQ(v["header"]["seq"].integer(), j);
          ASSERT_EQ(v["tactiles"].size(), 5u);
          for (size_t k = 0; k < 5; ++k) {
            const RosValue& b = v["tactiles"].element(k);
            EXPECT_EQ(b["pdc"].integer(), p.biotac.integer(j, columns[k]))
                << j << " " << fingers[k];
            EXPECT_EQ(b.find("electrodes") != nullptr, c.electrodes);
          }
        });
    EXPECT_EQ(n, static_cast<long long>(p.biotac.rows.size()));
  }
}

TEST(SynthBag, PushesAreThePlainPushLog) {
  const Plain& p = plain();
  const CsvTable& csv = p.pushes;
  for (const BagCase& c : kCases) {
    SCOPED_TRACE(c.name);
    const fs::path dir = bag_session(c);
    if (!c.push_topic) {
      EXPECT_EQ(test::read_text(dir / "pushes.csv"),
                test::read_text(plain_session_at_bag_start() / "pushes.csv"));
      continue;
    }
    BagReader reader((dir / "session.bag").string());
    const long long n = for_each_message(
        reader, "/pushlab/push",
        [&](long long i, const RosValue& v, long long) {
          EXPECT_NEAR(since_start(v["header"]["stamp"].nanoseconds()),
                      csv.number(i, csv.require_column("t_start")), 1e-9);
          EXPECT_EQ(v["push_id"].integer(),
                    csv.integer(i, csv.require_column("push_id")));
          for (const char* column :
               {"theta_deg", "alpha_deg", "distance_mm", "spring_disp_mm"}) {
            EXPECT_EQ(v[column].number(),
                      csv.number(i, csv.require_column(column)))
                << column;
          }
          for (const char* column : {"sequence", "repeat"}) {
            EXPECT_EQ(v[column].integer(),
                      csv.integer(i, csv.require_column(column)))
                << column;
          }
          EXPECT_EQ(v["label"].text(),
                    csv.rows[i][csv.require_column("label")]);
        });
    EXPECT_EQ(n, static_cast<long long>(csv.rows.size()));
  }
}

TEST(SynthBag, TruthIsThePlainSessionsAtTheSameStartTime) {
  const fs::path plain_dir = plain_session_at_bag_start();
  for (const BagCase& c : kCases) {
    SCOPED_TRACE(c.name);
    for (const char* file :
         {"poses.csv", "frames.csv", "pushes.csv", "disturbances.csv"}) {
      EXPECT_EQ(test::read_text(bag_session(c) / "truth" / file),
                test::read_text(plain_dir / "truth" / file))
          << file;
    }
  }
}

TEST(SynthBag, PythonRosbagReadsTheSameMessages) {
  const Plain& p = plain();
  // python3-rosbag decodes every message with classes genpy makes from the
  // stored definitions, whose MD5 sums genmsg computes from that text.
  const std::string script =
      "import sys, collections, rosbag\n"
      "bag = rosbag.Bag(sys.argv[1])\n"
      "count = collections.Counter(); ff = 0\n"
      "for topic, msg, t in bag.read_messages():\n"
      "    count[topic] += 1\n"
      "    if topic == '/rh/tactile': ff += msg.tactiles[0].pdc\n"
      "    if count[topic] == 1:\n"
      "        assert type(msg)._md5sum == "
      "bag.get_type_and_topic_info().msg_types[msg._type], topic\n"
      "for topic in sorted(count): print(topic, count[topic])\n"
      "print('ff_pdc_sum', ff)\n";
  const fs::path script_file = test::fresh_dir("synth-bag-python") / "read.py";
  test::write_text(script_file, script);
  long long ff_sum = 0;
  const int ff = p.biotac.require_column("ff_pdc");
  for (size_t j = 0; j < p.biotac.rows.size(); ++j) {
    ff_sum += p.biotac.integer(j, ff);
  }
  for (const BagCase& c : kCases) {
    SCOPED_TRACE(c.name);
    const test::RunResult r =
        test::run("/usr/bin/python3 " + test::q(script_file) + " " +
                  test::q(bag_session(c) / "session.bag"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::ostringstream expected;
    const size_t frames = p.frames.rows.size();
    expected << "/camera/camera_info " << frames << "\n"
             << image_topic(c) << " " << frames << "\n";
    if (c.push_topic)
      expected << "/pushlab/push " << p.pushes.rows.size() << "\n";
    expected << "/rh/tactile " << p.biotac.rows.size() << "\n"
             << "ff_pdc_sum " << ff_sum << "\n";
    EXPECT_EQ(r.output, expected.str());
  }
}

TEST(SynthBag, SameSeedSameBytes) {
  const std::string recipe =
      "density --pushes 1 --resolution 160x120 --duration-scale 0.1 "
      "--format bag";
  const fs::path a = test::generated_session("bag-bytes-a", recipe);
  const fs::path b = test::generated_session("bag-bytes-b", recipe + " -j 1");
  EXPECT_EQ(test::read_text(a / "session.bag"),
            test::read_text(b / "session.bag"));
}

}  // namespace
}  // namespace pushlab
