#pragma once

#include <cstdint>
#include <memory>
#include <string>

namespace pushlab {

// A message type as a bag's connection record stores it: the name, genmsg's
// MD5 sum and the full definition (the type's text, then each type it uses
// after a line of 80 '=' and `MSG: pkg/Type`).
struct RosMessageType {
  std::string datatype;
  std::string md5sum;
  std::string definition;
};

// rosbag's default chunk size (rosbag record --chunksize 768).
constexpr std::uint32_t kBagChunkThreshold = 768 * 1024;

// Writes a ROS 1 bag (format 2.0) with Debian's rosbag_storage, from messages
// given as serialized bytes: one connection per topic, chunked, compressed
// none | bz2 | lz4, indexed on close().
class BagWriter {
 public:
  // Throws SettingError naming `compression` for another value, OutputError
  // when the file cannot be created.
  BagWriter(const std::string& path, const std::string& compression,
            std::uint32_t chunk_threshold = kBagChunkThreshold);
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  // One message received at `receive_ns` (ns since the epoch, > 0). A topic
  // keeps the type of its first message.
  void write(const std::string& topic, const RosMessageType& type,
             long long receive_ns, const std::uint8_t* data, size_t size);
  // Writes the index and closes the file; the destructor does it otherwise.
  void close();

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace pushlab
