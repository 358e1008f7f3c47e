#include "pushlab/io/bag_reader.h"

#include <fmt/format.h>
#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <rosbag/view.h>

#include <algorithm>
#include <fstream>
#include <set>

#include "pushlab/io/bag_scan.h"
#include "pushlab/io/input_error.h"

namespace pushlab {

struct BagReader::Impl {
  virtual ~Impl() = default;
  virtual std::unique_ptr<BagCursor> messages(
      const std::set<std::string>& topics) = 0;
  std::vector<std::unique_ptr<BagConnection>> connections;
};

namespace {

std::string field_or(const std::map<std::string, std::string>& m,
                     const std::string& key) {
  const auto it = m.find(key);
  return it == m.end() ? "" : it->second;
}

// rosbag_storage throws BagException for a chunk that does not decompress
// or a message record its index points past; the bag's user gets the file.
[[noreturn]] void throw_damaged(const std::string& path,
                                const rosbag::BagException& e) {
  throw_in_file(path, fmt::format("damaged: a chunk or message its index "
                                  "names does not read back ({}, from "
                                  "rosbag_storage)",
                                  e.what()));
}

// rosbag_storage's reader: the index, chunk decompression and ordering.
class StorageImpl : public BagReader::Impl {
 public:
  explicit StorageImpl(const std::string& path) : bag_(path) {
    rosbag::View all(bag_);
    for (const rosbag::ConnectionInfo* c : all.getConnections()) {
      auto conn = std::make_unique<BagConnection>();
      conn->id = c->id;
      conn->topic = c->topic;
      conn->datatype = c->datatype;
      conn->md5sum = c->md5sum;
      conn->message_definition = c->msg_def;
      if (c->header) conn->callerid = field_or(*c->header, "callerid");
      by_id_[c->id] = conn.get();
      by_header_[c->header.get()] = conn.get();
      connections.push_back(std::move(conn));
    }
  }

  void topic_span(const std::string& topic, BagTopic* t) {
    rosbag::View view(bag_, rosbag::TopicQuery(topic));
    t->messages = view.size();
    if (t->messages > 0) {
      t->first_ns = static_cast<long long>(view.getBeginTime().toNSec());
      t->last_ns = static_cast<long long>(view.getEndTime().toNSec());
    }
  }

  std::unique_ptr<BagCursor> messages(
      const std::set<std::string>& topics) override;

  rosbag::Bag bag_;
  std::map<std::uint32_t, const BagConnection*> by_id_;
  // A message instance knows its connection by the header they share.
  std::map<const void*, const BagConnection*> by_header_;
};

// MessageInstance::write copies the serialized bytes into any stream with
// advance(n).
struct ByteSink {
  std::uint8_t* at;
  std::uint8_t* advance(std::uint32_t n) {
    std::uint8_t* p = at;
    at += n;
    return p;
  }
};

class StorageCursor : public BagCursor {
 public:
  StorageCursor(StorageImpl& impl, const std::set<std::string>& topics)
      : impl_(impl),
        view_(impl.bag_,
              [topics](const rosbag::ConnectionInfo* c) {
                return topics.count(c->topic) > 0;
              }),
        it_(view_.begin()) {}

  bool next(BagMessage& m) override {
    if (it_ == view_.end()) return false;
    try {
      const rosbag::MessageInstance& instance = *it_;
      buffer_.resize(instance.size());
      ByteSink sink{buffer_.data()};
      instance.write(sink);
      m.connection = impl_.by_header_.at(instance.getConnectionHeader().get());
      m.receive_ns = static_cast<long long>(instance.getTime().toNSec());
      ++it_;
    } catch (const rosbag::BagException& e) {
      throw_damaged(impl_.bag_.getFileName(), e);
    }
    m.data = buffer_.data();
    m.size = buffer_.size();
    return true;
  }

  bool skip() override {
    if (it_ == view_.end()) return false;
    try {
      ++it_;
    } catch (const rosbag::BagException& e) {
      throw_damaged(impl_.bag_.getFileName(), e);
    }
    return true;
  }

 private:
  StorageImpl& impl_;
  rosbag::View view_;
  rosbag::View::iterator it_;
  std::vector<std::uint8_t> buffer_;
};

std::unique_ptr<BagCursor> StorageImpl::messages(
    const std::set<std::string>& topics) {
  try {
    return std::make_unique<StorageCursor>(*this, topics);
  } catch (const rosbag::BagException& e) {
    throw_damaged(bag_.getFileName(), e);
  }
}

// pushlab's own reading of the records, for bags without a usable index.
class ScanImpl : public BagReader::Impl {
 public:
  struct Entry {
    long long time_ns;
    std::uint32_t conn;
    size_t chunk;
    std::uint64_t offset;
    std::uint32_t size;
  };

  ScanImpl(const std::string& path, const BagRecordScan& scan,
           BagSummary* summary)
      : in_(path, std::ios::binary), scan_(scan) {
    std::map<std::uint32_t, std::map<std::string, std::string>> conns;
    for (const auto& c : scan.connections) {
      conns[bag_field_u32(c, "conn")] = c;
    }
    long long lost_chunks = 0;
    for (size_t k = 0; k < scan.chunks.size(); ++k) {
      bool complete = false;
      const auto data = read_bag_chunk(in_, scan.chunks[k], &complete);
      if (!complete) ++lost_chunks;
      for (const BagRecord& r : parse_bag_records(data)) {
        if (r.op == 0x07) {
          // The connection's own header fields follow as its data.
          std::map<std::string, std::string> conn;
          parse_bag_fields(data.data() + r.data_offset, r.data_len, &conn);
          conn["topic"] = field_or(r.fields, "topic");
          conn["conn"] = field_or(r.fields, "conn");
          conns[bag_field_u32(r.fields, "conn")] = conn;
        } else if (r.op == 0x02) {
          entries_.push_back({bag_field_time_ns(r.fields, "time"),
                              bag_field_u32(r.fields, "conn"), k, r.data_offset,
                              r.data_len});
        }
      }
    }
    for (const auto& [id, c] : conns) {
      auto conn = std::make_unique<BagConnection>();
      conn->id = id;
      conn->topic = field_or(c, "topic");
      conn->datatype = field_or(c, "type");
      conn->md5sum = field_or(c, "md5sum");
      conn->message_definition = field_or(c, "message_definition");
      conn->callerid = field_or(c, "callerid");
      by_id_[id] = conn.get();
      connections.push_back(std::move(conn));
    }
    // Messages whose connection record was lost cannot be decoded.
    const size_t before = entries_.size();
    std::erase_if(entries_,
                  [&](const Entry& e) { return by_id_.count(e.conn) == 0; });
    std::stable_sort(
        entries_.begin(), entries_.end(),
        [](const Entry& a, const Entry& b) { return a.time_ns < b.time_ns; });
    summary->recovered = true;
    summary->warnings.push_back(fmt::format(
        "{}: {}; read {} messages from {} chunks by scanning its records{}{}",
        path,
        scan.index_pos == 0 ? "the bag was never indexed (a recorder that "
                              "stopped without closing it)"
                            : "the index is missing or unreadable",
        entries_.size(), scan.chunks.size(),
        scan.clean_end
            ? ""
            : fmt::format(" up to byte {} of {} ({})", scan.stop_offset,
                          scan.bytes, scan.stop_reason),
        lost_chunks || before != entries_.size()
            ? fmt::format("; {} chunk(s) only partly readable, {} messages "
                          "without a connection record dropped",
                          lost_chunks, before - entries_.size())
            : ""));
  }

  const std::vector<Entry>& entries() const { return entries_; }

  // The chunk's bytes, decompressed once per run of its messages.
  const std::vector<std::uint8_t>& chunk(size_t k) {
    if (k != cached_) {
      bool complete = false;
      cache_ = read_bag_chunk(in_, scan_.chunks[k], &complete);
      cached_ = k;
    }
    return cache_;
  }

  std::unique_ptr<BagCursor> messages(
      const std::set<std::string>& topics) override;

  std::map<std::uint32_t, const BagConnection*> by_id_;

 private:
  std::ifstream in_;
  BagRecordScan scan_;
  std::vector<Entry> entries_;
  std::vector<std::uint8_t> cache_;
  size_t cached_ = static_cast<size_t>(-1);
};

class ScanCursor : public BagCursor {
 public:
  ScanCursor(ScanImpl& impl, const std::set<std::string>& topics)
      : impl_(impl) {
    for (const auto& [id, c] : impl.by_id_) {
      if (topics.count(c->topic)) ids_.insert(id);
    }
  }
  bool next(BagMessage& m) override {
    const auto& entries = impl_.entries();
    while (at_ < entries.size() && !ids_.count(entries[at_].conn)) ++at_;
    if (at_ >= entries.size()) return false;
    const ScanImpl::Entry& e = entries[at_++];
    const auto& data = impl_.chunk(e.chunk);
    m.connection = impl_.by_id_.at(e.conn);
    m.receive_ns = e.time_ns;
    m.data = data.data() + e.offset;
    m.size = e.size;
    return true;
  }

  bool skip() override {
    const auto& entries = impl_.entries();
    while (at_ < entries.size() && !ids_.count(entries[at_].conn)) ++at_;
    if (at_ >= entries.size()) return false;
    ++at_;
    return true;
  }

 private:
  ScanImpl& impl_;
  std::set<std::uint32_t> ids_;
  size_t at_ = 0;
};

std::unique_ptr<BagCursor> ScanImpl::messages(
    const std::set<std::string>& topics) {
  return std::make_unique<ScanCursor>(*this, topics);
}

// Every chunk's index against its records, before rosbag_storage is given
// the index (it reads where an offset points, past its buffer if need be).
// Costs one decompression of every chunk at open.
bool index_matches_records(const std::string& path, const BagRecordScan& scan) {
  if (!bag_index_positions_match(scan)) return false;
  std::ifstream in(path, std::ios::binary);
  for (const BagRecordScan::Chunk& chunk : scan.chunks) {
    if (!bag_index_matches_records(in, chunk)) return false;
  }
  return true;
}

}  // namespace

BagReader::BagReader(const std::string& path) {
  summary_.path = path;
  // The top-level scan tells a bag from anything else, and gives the chunk
  // compression, which rosbag_storage does not expose.
  const BagRecordScan scan = scan_bag_records(path);
  summary_.bytes = scan.bytes;
  summary_.chunks = static_cast<int>(scan.chunks.size());
  for (const auto& c : scan.chunks) {
    auto& comp = summary_.compression[c.compression];
    ++comp.chunks;
    comp.compressed += c.data_len;
    comp.uncompressed += c.uncompressed;
  }
  std::string storage_error;
  if (scan.index_pos != 0 && scan.index_pos <= scan.bytes && scan.clean_end &&
      !index_matches_records(path, scan)) {
    storage_error =
        "its index does not match its records (one of: a position that is "
        "not a record's, an entry count its data do not hold, a chunk that "
        "does not decompress to the size it claims; checked before "
        "rosbag_storage reads it)";
  } else if (scan.index_pos != 0 && scan.index_pos <= scan.bytes &&
             scan.clean_end) {
    try {
      auto storage = std::make_unique<StorageImpl>(path);
      std::set<std::string> names;
      for (const auto& c : storage->connections) names.insert(c->topic);
      for (const std::string& name : names) {
        BagTopic t;
        t.topic = name;
        storage->topic_span(name, &t);
        summary_.topics.push_back(t);
      }
      impl_ = std::move(storage);
    } catch (const std::exception& e) {  // BagException, or ros::Time's
      storage_error = e.what();
    }
  }
  if (!impl_) {
    auto scanned = std::make_unique<ScanImpl>(path, scan, &summary_);
    if (!storage_error.empty()) {
      summary_.warnings.back() += " (rosbag_storage: " + storage_error + ")";
    }
    std::map<std::string, BagTopic> topics;
    for (const auto& c : scanned->connections)
      topics[c->topic].topic = c->topic;
    for (const auto& e : scanned->entries()) {
      BagTopic& t = topics[scanned->by_id_.at(e.conn)->topic];
      if (t.messages == 0 || e.time_ns < t.first_ns) t.first_ns = e.time_ns;
      if (t.messages == 0 || e.time_ns > t.last_ns) t.last_ns = e.time_ns;
      ++t.messages;
    }
    for (auto& [name, t] : topics) summary_.topics.push_back(t);
    impl_ = std::move(scanned);
  }
  for (BagTopic& t : summary_.topics) {
    for (const auto& c : impl_->connections) {
      if (c->topic != t.topic) continue;
      ++t.connections;
      if (t.datatype.empty()) {
        t.datatype = c->datatype;
        t.md5sum = c->md5sum;
      }
    }
    if (t.messages == 0) continue;
    if (summary_.messages == 0 || t.first_ns < summary_.start_ns) {
      summary_.start_ns = t.first_ns;
    }
    if (summary_.messages == 0 || t.last_ns > summary_.end_ns) {
      summary_.end_ns = t.last_ns;
    }
    summary_.messages += t.messages;
  }
}

BagReader::~BagReader() = default;

const BagTopic* BagReader::find_topic(const std::string& topic) const {
  for (const BagTopic& t : summary_.topics) {
    if (t.topic == topic) return &t;
  }
  return nullptr;
}

const BagTopic& BagReader::require_topic(const std::string& topic,
                                         const std::string& key) const {
  if (const BagTopic* t = find_topic(topic)) return *t;
  throw_in_file(summary_.path,
                fmt::format("no topic '{}' (named by {}); the bag's topics "
                            "are:{}",
                            topic, key, bag_topic_list(summary_)));
}

std::vector<const BagConnection*> BagReader::connections(
    const std::string& topic) const {
  std::vector<const BagConnection*> out;
  for (const auto& c : impl_->connections) {
    if (c->topic == topic) out.push_back(c.get());
  }
  return out;
}

std::unique_ptr<BagCursor> BagReader::messages(
    const std::vector<std::string>& topics) {
  return impl_->messages(std::set<std::string>(topics.begin(), topics.end()));
}

std::string bag_topic_list(const BagSummary& summary) {
  std::string out;
  for (const BagTopic& t : summary.topics) {
    out += fmt::format("\n  {} ({}, {} messages)", t.topic, t.datatype,
                       t.messages);
  }
  return out.empty() ? " none" : out;
}

double bag_topic_rate(const BagTopic& topic) {
  if (topic.messages < 2 || topic.last_ns <= topic.first_ns) return 0;
  return static_cast<double>(topic.messages - 1) /
         (1e-9 * static_cast<double>(topic.last_ns - topic.first_ns));
}

}  // namespace pushlab
