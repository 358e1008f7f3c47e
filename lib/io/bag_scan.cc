#include "pushlab/io/bag_scan.h"

#include <bzlib.h>
#include <fmt/format.h>
#include <roslz4/lz4s.h>

#include <algorithm>
#include <cstring>
#include <filesystem>

#include "pushlab/io/input_error.h"

namespace pushlab {
namespace {

constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr std::uint8_t kOpBagHeader = 0x03;
constexpr std::uint8_t kOpChunk = 0x05;
constexpr std::uint8_t kOpIndexData = 0x04;
constexpr std::uint8_t kOpMessageData = 0x02;
constexpr std::uint8_t kOpChunkInfo = 0x06;
constexpr std::uint8_t kOpConnection = 0x07;

std::uint32_t u32(const std::uint8_t* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

}  // namespace

bool parse_bag_fields(const std::uint8_t* p, size_t size,
                      std::map<std::string, std::string>* fields) {
  size_t at = 0;
  while (at < size) {
    if (size - at < 4) return false;
    const std::uint32_t len = u32(p + at);
    at += 4;
    if (len > size - at) return false;
    const char* f = reinterpret_cast<const char*>(p + at);
    const void* eq = std::memchr(f, '=', len);
    if (!eq) return false;
    const size_t name_len = static_cast<const char*>(eq) - f;
    (*fields)[std::string(f, name_len)] =
        std::string(f + name_len + 1, len - name_len - 1);
    at += len;
  }
  return true;
}

namespace {

std::uint8_t op_of(const std::map<std::string, std::string>& fields) {
  const auto it = fields.find("op");
  return it == fields.end() || it->second.size() != 1
             ? 0
             : static_cast<std::uint8_t>(it->second[0]);
}

// Top-level records are small except chunk data: headers are read whole,
// data only where needed.
bool read_exact(std::ifstream& in, void* out, size_t n) {
  in.read(static_cast<char*>(out), static_cast<std::streamsize>(n));
  return static_cast<size_t>(in.gcount()) == n;
}

// The output grows as far as the data decompress, up to `expected`: a size
// claimed by damaged data allocates nothing it does not fill.
constexpr size_t kGrowth = 1 << 20;

std::vector<std::uint8_t> decompress_bz2(const std::uint8_t* data, size_t n,
                                         size_t expected, bool* complete) {
  std::vector<std::uint8_t> out;
  bz_stream s{};
  BZ2_bzDecompressInit(&s, 0, 0);
  s.next_in = const_cast<char*>(reinterpret_cast<const char*>(data));
  s.avail_in = static_cast<unsigned>(n);
  int rc = BZ_OK;
  size_t produced = 0;
  while (rc == BZ_OK && produced < expected) {
    out.resize(std::min(expected, produced + kGrowth));
    s.next_out = reinterpret_cast<char*>(out.data() + produced);
    s.avail_out = static_cast<unsigned>(out.size() - produced);
    rc = BZ2_bzDecompress(&s);
    produced = out.size() - s.avail_out;
    if (rc == BZ_OK && s.avail_out > 0 && s.avail_in == 0) break;  // starved
  }
  out.resize(produced);
  BZ2_bzDecompressEnd(&s);
  *complete = rc == BZ_STREAM_END && out.size() == expected;
  return out;
}

// roslz4 decodes a whole block per call and needs room for all of it, so
// the output is allocated at once; lz4 cannot expand past ~1:255, which
// bounds `expected` (read_bag_chunk).
std::vector<std::uint8_t> decompress_lz4(const std::uint8_t* data, size_t n,
                                         size_t expected, bool* complete) {
  std::vector<std::uint8_t> out(expected);
  roslz4_stream s{};
  roslz4_decompressStart(&s);
  s.input_next = const_cast<char*>(reinterpret_cast<const char*>(data));
  s.input_left = static_cast<int>(n);
  s.output_next = reinterpret_cast<char*>(out.data());
  s.output_left = static_cast<int>(out.size());
  int rc = ROSLZ4_OK;
  while (rc == ROSLZ4_OK && s.output_left > 0 && s.input_left > 0) {
    rc = roslz4_decompress(&s);
  }
  out.resize(out.size() - static_cast<size_t>(s.output_left));
  roslz4_decompressEnd(&s);
  *complete = rc == ROSLZ4_STREAM_END && out.size() == expected;
  return out;
}

}  // namespace

std::uint32_t bag_field_u32(const std::map<std::string, std::string>& fields,
                            const std::string& name) {
  const auto it = fields.find(name);
  if (it == fields.end() || it->second.size() != 4) return 0;
  return u32(reinterpret_cast<const std::uint8_t*>(it->second.data()));
}

long long bag_field_time_ns(const std::map<std::string, std::string>& fields,
                            const std::string& name) {
  const auto it = fields.find(name);
  if (it == fields.end() || it->second.size() != 8) return 0;
  const auto* p = reinterpret_cast<const std::uint8_t*>(it->second.data());
  return u32(p) * 1000000000LL + u32(p + 4);
}

BagRecordScan scan_bag_records(const std::string& path) {
  BagRecordScan scan;
  std::error_code ec;
  scan.bytes = std::filesystem::file_size(path, ec);
  if (ec) throw_in_file(path, "cannot read the file (" + ec.message() + ")");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_in_file(path, "cannot open the file");
  if (scan.bytes == 0) {
    throw_in_file(path,
                  "empty file (0 bytes): expected a ROS bag (format 2.0) as "
                  "`rosbag record` writes it");
  }
  char magic[sizeof(kMagic) - 1] = {};
  if (!read_exact(in, magic, sizeof(magic)) ||
      std::memcmp(magic, kMagic, sizeof(magic)) != 0) {
    const std::string start(magic, strnlen(magic, sizeof(magic)));
    throw_in_file(path,
                  fmt::format("byte 0: not a ROS bag 2.0 (starts with '{}', "
                              "expected '#ROSBAG V2.0'){}",
                              start.substr(0, start.find('\n')),
                              start.rfind("#ROSBAG V1", 0) == 0
                                  ? "; bags of format 1.2 need `rosbag fix`"
                                  : ""));
  }
  std::uint64_t at = sizeof(kMagic) - 1;
  bool have_header = false;
  const auto stop = [&](const std::string& why) {
    scan.clean_end = false;
    scan.stop_offset = at;
    scan.stop_reason = why;
  };
  while (at < scan.bytes) {
    in.clear();
    in.seekg(static_cast<std::streamoff>(at));
    std::uint8_t len[4];
    if (!read_exact(in, len, 4)) {
      stop("a record header length cut off");
      break;
    }
    const std::uint32_t header_len = u32(len);
    if (header_len > scan.bytes - at - 4) {
      stop("a record header runs past the end of the file");
      break;
    }
    std::vector<std::uint8_t> header(header_len);
    std::map<std::string, std::string> fields;
    if (!read_exact(in, header.data(), header_len) ||
        !parse_bag_fields(header.data(), header_len, &fields) ||
        op_of(fields) == 0) {
      stop("a damaged record header");
      break;
    }
    const std::uint8_t op = op_of(fields);
    scan.record_starts.push_back(at);
    if (op == kOpChunkInfo) {
      const auto pos = fields.find("chunk_pos");
      if (pos != fields.end() && pos->second.size() == 8) {
        std::uint64_t chunk_pos = 0;
        std::memcpy(&chunk_pos, pos->second.data(), 8);
        scan.chunk_info_positions.push_back(chunk_pos);
      }
    }
    std::uint32_t data_len = 0;
    const bool have_len = read_exact(in, len, 4);
    if (have_len) data_len = u32(len);
    const std::uint64_t data_pos = at + 4 + header_len + 4;
    const std::uint64_t left =
        data_pos <= scan.bytes ? scan.bytes - data_pos : 0;
    if (!have_header) {
      if (op != kOpBagHeader) {
        stop("the first record is not the bag header");
        throw_in_file(path, fmt::format("byte {}: expected the bag header "
                                        "record (op 3), got op {}",
                                        at, op));
      }
      have_header = true;
      const auto it = fields.find("index_pos");
      if (it != fields.end() && it->second.size() == 8) {
        std::memcpy(&scan.index_pos, it->second.data(), 8);
      }
    }
    if (op == kOpChunk) {
      BagRecordScan::Chunk c;
      c.pos = at;
      c.data_pos = data_pos;
      const auto comp = fields.find("compression");
      c.compression = comp == fields.end() ? "none" : comp->second;
      c.uncompressed = bag_field_u32(fields, "size");
      // A recorder that died leaves its open chunk with a length of 0 and
      // its records running to the end of the file.
      const bool open = !have_len || (data_len == 0 && left > 0);
      c.complete = have_len && !open && data_len <= left;
      c.data_len = c.complete ? data_len : left;
      if (open && c.compression == "none") c.uncompressed = left;
      scan.chunks.push_back(c);
      if (!c.complete) {
        stop(open ? "a chunk that was never closed (the recorder stopped)"
                  : "a chunk cut off by the end of the file");
        break;
      }
    } else if (op == kOpIndexData && have_len && data_len <= left &&
               !scan.chunks.empty()) {
      // Version 1: count entries of (time sec, time nsec, offset), u32 each.
      std::vector<std::uint8_t> data(data_len);
      // rosbag_storage reads `count` entries, whatever the length says.
      if (bag_field_u32(fields, "count") * std::uint64_t{12} != data_len) {
        scan.chunks.back().index_count_mismatch = true;
      }
      if (bag_field_u32(fields, "ver") == 1 &&
          read_exact(in, data.data(), data_len)) {
        auto& offsets = scan.chunks.back().index_offsets;
        for (size_t k = 0; k + 12 <= data.size(); k += 12) {
          offsets.push_back(u32(data.data() + k + 8));
        }
      }
    } else if (op == kOpConnection && have_len && data_len <= left) {
      std::vector<std::uint8_t> data(data_len);
      std::map<std::string, std::string> conn;
      if (read_exact(in, data.data(), data_len) &&
          parse_bag_fields(data.data(), data_len, &conn)) {
        conn["topic"] = fields["topic"];
        conn["conn"] = fields["conn"];
        scan.connections.push_back(conn);
      } else {
        scan.damaged_connection = true;
      }
    }
    if (!have_len || data_len > left) {
      stop("a record cut off by the end of the file");
      break;
    }
    at = data_pos + data_len;
  }
  return scan;
}

std::vector<std::uint8_t> read_bag_chunk(std::ifstream& in,
                                         const BagRecordScan::Chunk& chunk,
                                         bool* complete) {
  std::vector<std::uint8_t> raw(chunk.data_len);
  in.clear();
  in.seekg(static_cast<std::streamoff>(chunk.data_pos));
  in.read(reinterpret_cast<char*>(raw.data()),
          static_cast<std::streamsize>(raw.size()));
  raw.resize(static_cast<size_t>(in.gcount()));
  // A size field is only a claim: never allocate more than the data can
  // hold. lz4 expands at most ~1:255. bz2 compresses a chunk of black frames
  // 1:10^4 and more, so its output grows only as far as the data decompress,
  // up to a claim of 256 MB (a chunk holds a few messages), beyond that
  // held to 1:256 too.
  const size_t by_ratio =
      std::min<std::uint64_t>(chunk.uncompressed, raw.size() * 256 + 4096);
  if (chunk.compression == "bz2") {
    const size_t cap = chunk.uncompressed <= (std::uint64_t{256} << 20)
                           ? chunk.uncompressed
                           : by_ratio;
    auto out = decompress_bz2(raw.data(), raw.size(), cap, complete);
    *complete = *complete && chunk.complete;
    return out;
  }
  if (chunk.compression == "lz4") {
    auto out = decompress_lz4(raw.data(), raw.size(), by_ratio, complete);
    *complete = *complete && chunk.complete;
    return out;
  }
  *complete = chunk.complete && raw.size() == chunk.data_len;
  return raw;
}

std::vector<BagRecord> parse_bag_records(
    const std::vector<std::uint8_t>& data) {
  std::vector<BagRecord> records;
  size_t at = 0;
  while (data.size() - at >= 4) {
    const std::uint32_t header_len = u32(data.data() + at);
    if (header_len > data.size() - at - 4) break;
    BagRecord r;
    r.offset = at;
    if (!parse_bag_fields(data.data() + at + 4, header_len, &r.fields)) break;
    r.op = op_of(r.fields);
    const size_t len_at = at + 4 + header_len;
    if (data.size() - len_at < 4) break;
    r.data_len = u32(data.data() + len_at);
    r.data_offset = len_at + 4;
    if (r.data_len > data.size() - r.data_offset) break;
    at = r.data_offset + r.data_len;
    records.push_back(std::move(r));
  }
  return records;
}

bool bag_index_matches_records(std::ifstream& in,
                               const BagRecordScan::Chunk& chunk) {
  bool complete = false;
  const std::vector<std::uint8_t> data = read_bag_chunk(in, chunk, &complete);
  // rosbag_storage allocates the size the chunk claims: it must be what
  // the data decompress to (a damaged one asked for 256 MB: fuzzing).
  if (chunk.index_count_mismatch || !complete ||
      data.size() != chunk.uncompressed) {
    return false;
  }
  std::vector<std::uint64_t> starts;
  for (const BagRecord& r : parse_bag_records(data)) {
    if (r.op == kOpMessageData) starts.push_back(r.offset);
  }
  for (const std::uint32_t offset : chunk.index_offsets) {
    if (!std::binary_search(starts.begin(), starts.end(), offset)) {
      return false;
    }
  }
  return true;
}

bool bag_index_positions_match(const BagRecordScan& scan) {
  const auto is_record = [&](std::uint64_t pos) {
    return std::binary_search(scan.record_starts.begin(),
                              scan.record_starts.end(), pos);
  };
  // A bag without connections has its (empty) index section at the end.
  const bool index_at_record =
      is_record(scan.index_pos) || scan.index_pos == scan.bytes;
  if (scan.damaged_connection || !index_at_record) return false;
  for (const std::uint64_t pos : scan.chunk_info_positions) {
    const bool chunk = std::any_of(
        scan.chunks.begin(), scan.chunks.end(),
        [&](const BagRecordScan::Chunk& c) { return c.pos == pos; });
    if (!chunk) return false;
  }
  return true;
}

}  // namespace pushlab
