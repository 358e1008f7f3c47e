// The ROS bag reader on real bags written by ROS's recorder. Expected
// topics, types, counts and field values are those of Debian's python3-rosbag
// (an independent reader) on the same files; the MD5 sums are genmsg's, as
// stored in the bags' connection records.

#include "pushlab/io/bag_reader.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include "pushlab/io/bag_writer.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/ros_message.h"
#include "pushlab/io/ros_msg_definition.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

std::string bag(const std::string& name) {
  return test::real_data("rosbag/" + name).string();
}

struct ExpectedTopic {
  const char* topic;
  const char* type;
  long long messages;
};

// python3-rosbag: Bag.get_type_and_topic_info() on example.bag.
const ExpectedTopic kExampleTopics[] = {
    {"/rosout", "rosgraph_msgs/Log", 10},
    {"/tf", "tf/tfMessage", 2688},
    {"/tf_static", "tf2_msgs/TFMessage", 1},
    {"/turtle1/cmd_vel", "geometry_msgs/Twist", 357},
    {"/turtle1/color_sensor", "turtlesim/Color", 1351},
    {"/turtle1/pose", "turtlesim/Pose", 1344},
    {"/turtle2/cmd_vel", "geometry_msgs/Twist", 208},
    {"/turtle2/color_sensor", "turtlesim/Color", 1344},
    {"/turtle2/pose", "turtlesim/Pose", 1344},
};

void expect_example_topics(const BagReader& reader) {
  const BagSummary& s = reader.summary();
  ASSERT_EQ(s.topics.size(), std::size(kExampleTopics));
  for (size_t i = 0; i < s.topics.size(); ++i) {
    EXPECT_EQ(s.topics[i].topic, kExampleTopics[i].topic);
    EXPECT_EQ(s.topics[i].datatype, kExampleTopics[i].type);
    EXPECT_EQ(s.topics[i].messages, kExampleTopics[i].messages)
        << s.topics[i].topic;
  }
  EXPECT_EQ(s.messages, 8647);
  // get_start_time() / get_end_time(): 1396293887.844784, 1396293909.5448701
  EXPECT_EQ(s.start_ns, 1396293887844783943LL);
  EXPECT_EQ(s.end_ns, 1396293909544870199LL);
}

TEST(BagReader, ExampleBagsOfEveryCompressionListTheReferenceTopics) {
  for (const char* name :
       {"example.bag", "example-bz2.bag", "example-lz4.bag"}) {
    SCOPED_TRACE(name);
    const BagReader reader(bag(name));
    expect_example_topics(reader);
    EXPECT_FALSE(reader.summary().recovered);
    EXPECT_TRUE(reader.summary().warnings.empty());
  }
  // get_compression_info(): one chunk each, 743449 bytes uncompressed in
  // the compressed bags, 135692 (bz2) and 216940 (lz4) compressed.
  const BagReader bz2(bag("example-bz2.bag"));
  ASSERT_EQ(bz2.summary().compression.count("bz2"), 1u);
  EXPECT_EQ(bz2.summary().compression.at("bz2").uncompressed, 743449u);
  EXPECT_EQ(bz2.summary().compression.at("bz2").compressed, 135692u);
  const BagReader lz4(bag("example-lz4.bag"));
  EXPECT_EQ(lz4.summary().compression.at("lz4").compressed, 216940u);
  EXPECT_EQ(BagReader(bag("example.bag")).summary().topics[0].connections, 3);
}

TEST(BagReader, StoredDefinitionsGiveTheStoredMd5Sums) {
  BagReader reader(bag("example.bag"));
  for (const BagTopic& t : reader.summary().topics) {
    for (const BagConnection* c : reader.connections(t.topic)) {
      const RosMsgDefinition def(c->datatype, c->message_definition, "test");
      EXPECT_EQ(def.md5sum(), c->md5sum) << c->topic << " " << c->datatype;
    }
  }
}

TEST(BagReader, DecodesMessagesByTheirStoredDefinitions) {
  BagReader reader(bag("example-lz4.bag"));
  const auto defs = [&](const std::string& topic) {
    const BagConnection* c = reader.connections(topic).front();
    return std::make_unique<RosMsgDefinition>(c->datatype,
                                              c->message_definition, topic);
  };
  // python3-rosbag, first /turtle1/pose message: x = y = 5.544444561004639.
  {
    auto def = defs("/turtle1/pose");
    auto cursor = reader.messages({"/turtle1/pose"});
    BagMessage m;
    ASSERT_TRUE(cursor->next(m));
    EXPECT_EQ(m.receive_ns, 1396293888056045055LL);
    const RosValue v = decode_ros_message(*def, m.data, m.size, "pose");
    EXPECT_DOUBLE_EQ(v["x"].number(), 5.544444561004639);
    EXPECT_DOUBLE_EQ(v["y"].number(), 5.544444561004639);
    EXPECT_EQ(v["theta"].number(), 0.0);
    long long n = 1;
    while (cursor->next(m)) ++n;
    EXPECT_EQ(n, 1344);
  }
  // First /rosout: header stamp, level 2, name, msg, line 205, topics.
  {
    auto def = defs("/rosout");
    auto cursor = reader.messages({"/rosout"});
    BagMessage m;
    ASSERT_TRUE(cursor->next(m));
    const RosValue v = decode_ros_message(*def, m.data, m.size, "rosout");
    EXPECT_EQ(v["header"]["stamp"].nanoseconds(), 1396293887843869098LL);
    EXPECT_EQ(v["level"].integer(), 2);
    EXPECT_EQ(v["name"].text(), "/record_1396293886837508126");
    EXPECT_EQ(v["msg"].text(), "Subscribing to /rosout");
    EXPECT_EQ(v["line"].integer(), 205);
    ASSERT_EQ(v["topics"].size(), 1u);
    EXPECT_EQ(v["topics"].element(0).text(), "/rosout");
  }
  // First /tf: one transform world -> turtle2, x = 4.
  {
    auto def = defs("/tf");
    auto cursor = reader.messages({"/tf"});
    BagMessage m;
    ASSERT_TRUE(cursor->next(m));
    const RosValue v = decode_ros_message(*def, m.data, m.size, "tf");
    ASSERT_EQ(v["transforms"].size(), 1u);
    const RosValue& tf = v["transforms"].element(0);
    EXPECT_EQ(tf["header"]["frame_id"].text(), "world");
    EXPECT_EQ(tf["child_frame_id"].text(), "turtle2");
    EXPECT_EQ(tf["transform"]["translation"]["x"].number(), 4.0);
    EXPECT_EQ(tf["header"]["stamp"].nanoseconds(), 1396293888056065082LL);
  }
}

TEST(BagReader, UnsortedChunksComeOutInTimeOrder) {
  BagReader reader(bag("example-unsorted-chunks.bag"));
  ASSERT_EQ(reader.summary().topics.size(), 1u);
  EXPECT_EQ(reader.summary().topics[0].datatype, "std_msgs/String");
  EXPECT_EQ(reader.summary().chunks, 3);
  const BagConnection* c = reader.connections("foo").front();
  const RosMsgDefinition def(c->datatype, c->message_definition, "foo");
  auto cursor = reader.messages({"foo"});
  BagMessage m;
  // The chunks hold t = 2, 3, 1 s with data "2", "3", "1".
  for (const char* expected : {"1", "2", "3"}) {
    ASSERT_TRUE(cursor->next(m));
    EXPECT_EQ(decode_ros_message(def, m.data, m.size, "foo")["data"].text(),
              expected);
    EXPECT_EQ(m.receive_ns, std::stoll(expected) * 1000000000LL);
  }
  EXPECT_FALSE(cursor->next(m));
}

TEST(BagReader, EmptyFileAndMessagelessBag) {
  try {
    BagReader reader(bag("empty-file.bag"));
    FAIL() << "an empty file opened";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("empty-file.bag: empty file"),
              std::string::npos)
        << e.what();
  }
  const BagReader none(bag("no-messages.bag"));
  EXPECT_EQ(none.summary().messages, 0);
  // Its index sits at the end of the file: a well-formed empty bag.
  EXPECT_FALSE(none.summary().recovered);
  EXPECT_TRUE(none.summary().warnings.empty());
  EXPECT_TRUE(none.summary().topics.empty());
  try {
    none.require_topic("/camera/image_raw", "video.topic");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no topic '/camera/image_raw' (named "
                                         "by video.topic); the bag's topics "
                                         "are: none"),
              std::string::npos)
        << e.what();
  }
}

// Every message of `name` as (time, topic, bytes), in time order.
std::vector<std::tuple<long long, std::string, std::string>> all_messages(
    BagReader& reader) {
  std::vector<std::string> topics;
  for (const BagTopic& t : reader.summary().topics) topics.push_back(t.topic);
  auto cursor = reader.messages(topics);
  std::vector<std::tuple<long long, std::string, std::string>> out;
  BagMessage m;
  while (cursor->next(m)) {
    out.emplace_back(
        m.receive_ns, m.connection->topic,
        std::string(reinterpret_cast<const char*>(m.data), m.size));
  }
  return out;
}

fs::path truncated_copy(const std::string& name, double fraction) {
  const fs::path out = test::test_tmp() / ("cut-" + name);
  std::ifstream in(bag(name), std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  bytes.resize(static_cast<size_t>(bytes.size() * fraction));
  std::ofstream(out, std::ios::binary) << bytes;
  return out;
}

TEST(BagReader, TruncatedBagsAreReadAsFarAsTheirDataGo) {
  // Cut inside each bag's one chunk: uncompressed records are read up to
  // the cut; these bz2 and lz4 chunks are each one compressed block (under
  // bz2's 900 kB and roslz4's block size), which decodes only whole.
  const struct {
    const char* name;
    double fraction;
    bool some_left;
  } cases[] = {{"example.bag", 0.6, true},
               {"example-bz2.bag", 0.3, false},
               {"example-lz4.bag", 0.3, false}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    BagReader whole(bag(c.name));
    const auto original = all_messages(whole);
    const fs::path cut = truncated_copy(c.name, c.fraction);
    BagReader reader(cut.string());
    EXPECT_TRUE(reader.summary().recovered);
    ASSERT_EQ(reader.summary().warnings.size(), 1u);
    EXPECT_NE(reader.summary().warnings[0].find("chunk cut off"),
              std::string::npos)
        << reader.summary().warnings[0];
    const auto recovered = all_messages(reader);
    if (c.some_left) {
      EXPECT_GT(recovered.size(), original.size() / 8);
      EXPECT_LT(recovered.size(), original.size());
    } else {
      EXPECT_TRUE(recovered.empty());
    }
    // What is left is whole messages, each byte-identical to the original.
    std::multiset<std::tuple<long long, std::string, std::string>> pool(
        original.begin(), original.end());
    for (const auto& m : recovered) EXPECT_EQ(pool.count(m), 1u);
  }
}

// Chunks of black frames, compressed far beyond what a size claim is
// otherwise held to (bz2 1:10^4 and more) or bigger than a decompression
// step (an lz4 chunk of 2 MB: roslz4 needs room for a whole block), must
// still be read whole, by rosbag_storage. (The bz2 one once failed the
// decompressed-size check, and the scan then cut it short, losing the
// messages with a warning; the lz4 one did when its output grew by 1 MB.)
TEST(BagReader, HighlyCompressedChunksAreReadWhole) {
  const RosMessageType blob{"test/Blob", "0123456789abcdef0123456789abcdef",
                            "uint8[] data\n"};
  const std::uint32_t n = 2 << 20;  // zeros: a black 2048x1024 frame
  std::vector<std::uint8_t> message(4 + n, 0);
  std::memcpy(message.data(), &n, 4);
  for (const std::string compression : {"bz2", "lz4"}) {
    SCOPED_TRACE(compression);
    const fs::path dir = test::fresh_dir("bag-black-" + compression);
    const std::string path = (dir / "black.bag").string();
    {
      BagWriter writer(path, compression);
      for (int k = 0; k < 3; ++k) {
        writer.write("/blob", blob, 1600000000'000000000LL + k * 100'000'000LL,
                     message.data(), message.size());
      }
      writer.close();
    }
    ASSERT_LT(fs::file_size(path), 100000u);  // 1:60 and more overall
    BagReader reader(path);
    EXPECT_FALSE(reader.summary().recovered);
    EXPECT_TRUE(reader.summary().warnings.empty())
        << reader.summary().warnings.front();
    const auto messages = all_messages(reader);
    ASSERT_EQ(messages.size(), 3u);
    for (const auto& m : messages) {
      EXPECT_EQ(std::get<2>(m), std::string(message.begin(), message.end()));
    }
  }
}

// An index record whose entry count is more than its data hold:
// rosbag_storage reads `count` entries, the extra one from the next record's
// bytes (an offset far past its chunk). The scan reads the messages instead.
TEST(BagReader, IndexCountPastItsDataIsReadByTheScan) {
  std::string bytes = test::read_text(bag("example-lz4.bag"));
  const std::string version = "#ROSBAG V2.0\n";
  size_t at = version.size();
  bool changed = false;
  const auto u32 = [&](size_t p) {
    std::uint32_t v;
    std::memcpy(&v, bytes.data() + p, 4);
    return v;
  };
  while (at + 4 < bytes.size() && !changed) {
    const size_t header = at + 4, end = header + u32(at);
    std::map<std::string, size_t> value_at;
    std::string op;
    for (size_t p = header; p < end;) {
      const std::uint32_t len = u32(p);
      const std::string field = bytes.substr(p + 4, len);
      const size_t eq = field.find('=');
      value_at[field.substr(0, eq)] = p + 4 + eq + 1;
      if (field.substr(0, eq) == "op") op = field.substr(eq + 1);
      p += 4 + len;
    }
    if (op == std::string(1, '\x04')) {
      const std::uint32_t count = u32(value_at.at("count")) + 1;
      std::memcpy(bytes.data() + value_at.at("count"), &count, 4);
      changed = true;
    }
    at = end + 4 + u32(end);
  }
  ASSERT_TRUE(changed);
  const fs::path damaged = test::fresh_dir("bag-index-count") / "damaged.bag";
  test::write_text(damaged, bytes);
  BagReader whole(bag("example-lz4.bag"));
  BagReader reader(damaged.string());
  EXPECT_TRUE(reader.summary().recovered);
  ASSERT_EQ(reader.summary().warnings.size(), 1u);
  EXPECT_NE(reader.summary().warnings[0].find("an entry count its data do "
                                              "not hold"),
            std::string::npos)
      << reader.summary().warnings[0];
  EXPECT_EQ(all_messages(reader).size(), all_messages(whole).size());
}

TEST(BagReader, NotABagNamesTheFileAndOffset) {
  const fs::path path = test::test_tmp() / "not-a-bag.bag";
  std::ofstream(path) << "t,ff_pdc\n0,1\n";
  try {
    BagReader reader(path.string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("byte 0: not a ROS bag 2.0"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace pushlab
