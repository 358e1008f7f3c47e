#include "pushlab/io/bag_writer.h"

#include <fmt/format.h>
#include <rosbag/bag.h>
#include <rosbag/exceptions.h>

#include <boost/make_shared.hpp>
#include <cstring>
#include <map>
#include <memory>
#include <stdexcept>
#include <vector>

#include "pushlab/io/output_dir.h"

namespace pushlab {
namespace {

// A message that is already serialized, for rosbag's Bag::write<T>: its type
// comes with each instance (as topic_tools::ShapeShifter does), its bytes
// are written as they are.
struct RawRosMessage {
  const RosMessageType* type = nullptr;
  const std::uint8_t* data = nullptr;
  std::uint32_t size = 0;
};

}  // namespace
}  // namespace pushlab

namespace ros::message_traits {

template <>
struct MD5Sum<pushlab::RawRosMessage> {
  static const char* value(const pushlab::RawRosMessage& m) {
    return m.type->md5sum.c_str();
  }
  static const char* value() { return "*"; }
};

template <>
struct DataType<pushlab::RawRosMessage> {
  static const char* value(const pushlab::RawRosMessage& m) {
    return m.type->datatype.c_str();
  }
  static const char* value() { return "*"; }
};

template <>
struct Definition<pushlab::RawRosMessage> {
  static const char* value(const pushlab::RawRosMessage& m) {
    return m.type->definition.c_str();
  }
  static const char* value() { return ""; }
};

}  // namespace ros::message_traits

namespace ros::serialization {

template <>
struct Serializer<pushlab::RawRosMessage> {
  template <typename Stream>
  static void write(Stream& stream, const pushlab::RawRosMessage& m) {
    std::memcpy(stream.advance(m.size), m.data, m.size);
  }
  static std::uint32_t serializedLength(const pushlab::RawRosMessage& m) {
    return m.size;
  }
};

}  // namespace ros::serialization

namespace pushlab {

struct BagWriter::Impl {
  std::string path;
  std::unique_ptr<rosbag::Bag> bag = std::make_unique<rosbag::Bag>();
  bool open = false;
  // The connection header of each topic, as `rosbag record` writes it.
  std::map<std::string, boost::shared_ptr<ros::M_string>> headers;
};

namespace {

// rosbag::Bag's destructor closes it, and a close that fails to write (a
// full disk) throws there, which ends the process in std::terminate. A bag
// whose write failed is therefore never destroyed: it stays reachable here
// until the process ends (its error is on its way to exit 2).
void abandon(std::unique_ptr<rosbag::Bag>& bag) {
  static auto* failed = new std::vector<std::unique_ptr<rosbag::Bag>>;
  failed->push_back(std::move(bag));
}

rosbag::CompressionType compression_type(const std::string& name) {
  if (name == "none") return rosbag::compression::Uncompressed;
  if (name == "bz2") return rosbag::compression::BZ2;
  if (name == "lz4") return rosbag::compression::LZ4;
  throw std::invalid_argument(fmt::format(
      "bag compression: expected none, bz2 or lz4, got '{}'", name));
}

}  // namespace

BagWriter::BagWriter(const std::string& path, const std::string& compression,
                     std::uint32_t chunk_threshold)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  const rosbag::CompressionType type = compression_type(compression);
  try {
    impl_->bag->open(path, rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    throw OutputError(
        fmt::format("{}: cannot create the bag: {}", path, e.what()));
  }
  impl_->open = true;
  impl_->bag->setCompression(type);
  impl_->bag->setChunkThreshold(chunk_threshold);
}

BagWriter::~BagWriter() {
  try {
    close();
  } catch (const std::exception&) {
    // A destructor must not throw; an unclosed bag is left unindexed.
  }
}

void BagWriter::write(const std::string& topic, const RosMessageType& type,
                      long long receive_ns, const std::uint8_t* data,
                      size_t size) {
  auto& header = impl_->headers[topic];
  if (!header) {
    header = boost::make_shared<ros::M_string>(
        ros::M_string{{"callerid", std::string("/pushlab_synth")},
                      {"latching", std::string("0")},
                      {"md5sum", type.md5sum},
                      {"message_definition", type.definition},
                      {"topic", topic},
                      {"type", type.datatype}});
  }
  ros::Time time;
  time.fromNSec(static_cast<std::uint64_t>(receive_ns));
  const RawRosMessage message{&type, data, static_cast<std::uint32_t>(size)};
  try {
    impl_->bag->write(topic, time, message, header);
  } catch (const rosbag::BagException& e) {
    impl_->open = false;
    abandon(impl_->bag);
    throw OutputError(fmt::format("{}: cannot write topic {}: {}", impl_->path,
                                  topic, e.what()));
  }
}

void BagWriter::close() {
  if (!impl_->open) return;
  impl_->open = false;
  try {
    impl_->bag->close();
  } catch (const rosbag::BagException& e) {
    abandon(impl_->bag);
    throw OutputError(fmt::format("{}: cannot write the bag's index: {}",
                                  impl_->path, e.what()));
  }
}

}  // namespace pushlab
