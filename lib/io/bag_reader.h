#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace pushlab {

// One publisher connection of a bag: its topic, type and the message
// definition it was recorded with.
struct BagConnection {
  std::uint32_t id = 0;
  std::string topic;
  std::string datatype;
  std::string md5sum;
  std::string message_definition;
  std::string callerid;
};

struct BagTopic {
  std::string topic;
  std::string datatype;
  std::string md5sum;
  long long messages = 0;
  long long first_ns = 0;  // receive time (the bag's record time)
  long long last_ns = 0;
  int connections = 0;
};

struct BagSummary {
  std::string path;
  std::uint64_t bytes = 0;
  long long messages = 0;
  long long start_ns = 0;
  long long end_ns = 0;
  int chunks = 0;
  // Chunks per compression ("none", "bz2", "lz4") and their sizes.
  struct Compression {
    int chunks = 0;
    std::uint64_t compressed = 0;
    std::uint64_t uncompressed = 0;
  };
  std::map<std::string, Compression> compression;
  std::vector<BagTopic> topics;  // sorted by name
  // Read by pushlab's own record scan (no usable index): what was found.
  bool recovered = false;
  std::vector<std::string> warnings;
};

// One message: its connection, receive time and serialized bytes (valid
// until the next call on the cursor that gave it).
struct BagMessage {
  const BagConnection* connection = nullptr;
  long long receive_ns = 0;
  const std::uint8_t* data = nullptr;
  size_t size = 0;
};

// Streams the messages of some topics in receive-time order.
class BagCursor {
 public:
  virtual ~BagCursor() = default;
  // False at the end.
  virtual bool next(BagMessage& message) = 0;
  // Steps over the next message without reading its bytes (the index
  // alone); false at the end.
  virtual bool skip() = 0;
};

// A ROS 1 bag (format 2.0). Indexed bags are read with Debian's
// rosbag_storage (chunks, bz2 and lz4, unsorted chunks); a bag whose index
// is missing or cut off (a crashed or killed recorder, a truncated copy) is
// read by a scan of its records as far as the data go, with a warning of
// what was recovered, the way `rosbag reindex` would.
class BagReader {
 public:
  // Throws InputError naming the file (and the byte offset) when nothing
  // can be read.
  explicit BagReader(const std::string& path);
  ~BagReader();
  BagReader(const BagReader&) = delete;
  BagReader& operator=(const BagReader&) = delete;

  const BagSummary& summary() const { return summary_; }
  const BagTopic* find_topic(const std::string& topic) const;
  // The topic, or InputError naming `key` (where it was asked for) and
  // listing the topics the bag has.
  const BagTopic& require_topic(const std::string& topic,
                                const std::string& key) const;
  // The connections of a topic (one per publisher).
  std::vector<const BagConnection*> connections(const std::string& topic) const;

  std::unique_ptr<BagCursor> messages(const std::vector<std::string>& topics);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
  BagSummary summary_;
};

// The types a topic table row shows, "a (2 connections)" style, and the
// rate of a topic: (n - 1) / span, 0 for fewer than two messages.
double bag_topic_rate(const BagTopic& topic);
// "\n  TOPIC (TYPE, N messages)" per topic, or " none": for messages.
std::string bag_topic_list(const BagSummary& summary);

}  // namespace pushlab
