#pragma once

#include <cstdint>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace pushlab {

// The top level of a ROS bag 2.0 file, read record by record from the
// start (bag format: wiki.ros.org/Bags/Format/2.0). It needs no index, so
// it reads what a crashed recorder or a truncated copy left.
struct BagRecordScan {
  std::uint64_t bytes = 0;      // file size
  std::uint64_t index_pos = 0;  // from the file header; 0: never indexed
  struct Chunk {
    std::uint64_t pos = 0;       // the chunk record
    std::uint64_t data_pos = 0;  // its (compressed) data
    std::uint64_t data_len = 0;  // as far as the file holds it
    std::string compression;     // none | bz2 | lz4
    std::uint64_t uncompressed = 0;
    bool complete = true;  // false: cut off or never closed
    // Where the index records (op 4) after the chunk put its messages: the
    // offsets of their records in the uncompressed bytes.
    std::vector<std::uint32_t> index_offsets;
    // An index record whose `count` is not what its data length holds.
    bool index_count_mismatch = false;
  };
  std::vector<Chunk> chunks;
  // Top-level connection records (the index section repeats them).
  std::vector<std::map<std::string, std::string>> connections;
  // Where every top-level record read starts, in file order, and the
  // chunk positions the index's chunk info records (op 6) give.
  std::vector<std::uint64_t> record_starts;
  std::vector<std::uint64_t> chunk_info_positions;
  // A top-level connection record whose data (its fields) did not parse.
  bool damaged_connection = false;
  bool clean_end = true;          // every record ended where the file does
  std::uint64_t stop_offset = 0;  // where reading stopped, when not clean
  std::string stop_reason;
};

// Throws InputError naming the file (and the byte offset) when it is not
// a bag 2.0 at all.
BagRecordScan scan_bag_records(const std::string& path);

// One record of a chunk's data: op, header fields, data span.
struct BagRecord {
  std::uint64_t offset = 0;  // where the record starts in the chunk's bytes
  std::uint8_t op = 0;
  std::map<std::string, std::string> fields;
  std::uint64_t data_offset = 0;  // in the chunk's uncompressed bytes
  std::uint32_t data_len = 0;
};

// A chunk's uncompressed bytes, as many as decompress (all of them for a
// complete chunk); `complete` says whether that was all.
std::vector<std::uint8_t> read_bag_chunk(std::ifstream& in,
                                         const BagRecordScan::Chunk& chunk,
                                         bool* complete);
// The records of a chunk's bytes up to the first that is cut off.
std::vector<BagRecord> parse_bag_records(const std::vector<std::uint8_t>& data);

// Whether the index section's pointers (the header's index_pos, each chunk
// info's chunk_pos) land on records this scan read, and every connection
// record's fields parsed: rosbag_storage seeks there and parses what it
// finds, past its buffer when a length in it is wrong.
bool bag_index_positions_match(const BagRecordScan& scan);

// Whether every offset the index gives a chunk (index_offsets) is the
// start of a message record in its bytes: rosbag_storage trusts them, and
// one that points into the middle of a record has it read past its buffer.
bool bag_index_matches_records(std::ifstream& in,
                               const BagRecordScan::Chunk& chunk);

// Header fields `len name=value` packed in `size` bytes (a record header,
// or a connection record's data); false when damaged.
bool parse_bag_fields(const std::uint8_t* p, size_t size,
                      std::map<std::string, std::string>* fields);
// Header fields are raw bytes: these read the binary ones.
std::uint32_t bag_field_u32(const std::map<std::string, std::string>& fields,
                            const std::string& name);
long long bag_field_time_ns(const std::map<std::string, std::string>& fields,
                            const std::string& name);

}  // namespace pushlab
