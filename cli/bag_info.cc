// `pushlab info BAG`: what a ROS bag holds, the way `rosbag info` shows it.

#include "bag_info.h"

#include <fmt/chrono.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <set>

#include "pushlab/io/bag_reader.h"

namespace pushlab {
namespace {

std::string epoch_text(long long ns) {
  const auto tp = std::chrono::sys_time<std::chrono::seconds>(
      std::chrono::seconds(ns / 1000000000LL));
  return fmt::format("{}.{:09d} ({:%Y-%m-%d %H:%M:%S} UTC)", ns / 1000000000LL,
                     ns % 1000000000LL, tp);
}

std::string size_text(std::uint64_t bytes) {
  if (bytes >= (1u << 20)) {
    return fmt::format("{:.1f} MB ({} bytes)", bytes / 1048576.0, bytes);
  }
  return fmt::format("{:.1f} KB ({} bytes)", bytes / 1024.0, bytes);
}

}  // namespace

int print_bag_info(const std::string& path) {
  const BagReader bag(path);
  const BagSummary& s = bag.summary();
  for (const auto& w : s.warnings) spdlog::warn("{}", w);
  fmt::print("path:         {}\n", s.path);
  fmt::print("version:      2.0{}\n",
             s.recovered ? " (no usable index: read by a record scan)" : "");
  if (s.messages > 0) {
    fmt::print("duration:     {:.6f} s\n", 1e-9 * (s.end_ns - s.start_ns));
    fmt::print("start:        {}\n", epoch_text(s.start_ns));
    fmt::print("end:          {}\n", epoch_text(s.end_ns));
  }
  fmt::print("size:         {}\n", size_text(s.bytes));
  fmt::print("messages:     {}{}\n", s.messages,
             s.messages == 0 ? " (the bag holds no messages)" : "");
  std::string compression;
  for (const auto& [name, c] : s.compression) {
    compression +=
        fmt::format("{}{} [{}/{} chunks", compression.empty() ? "" : ", ", name,
                    c.chunks, s.chunks);
    if (name != "none" && c.uncompressed > 0) {
      compression +=
          fmt::format("; {:.1f}%", 100.0 * c.compressed / c.uncompressed);
    }
    compression += "]";
  }
  fmt::print("compression:  {}\n",
             compression.empty() ? "none [0 chunks]" : compression);
  std::set<std::pair<std::string, std::string>> types;
  for (const BagTopic& t : s.topics) types.insert({t.datatype, t.md5sum});
  bool first = true;
  for (const auto& [type, md5] : types) {
    fmt::print("{}{} [{}]\n", first ? "types:        " : "              ", type,
               md5);
    first = false;
  }
  size_t width = 0;
  for (const BagTopic& t : s.topics) width = std::max(width, t.topic.size());
  first = true;
  for (const BagTopic& t : s.topics) {
    const double rate = bag_topic_rate(t);
    fmt::print(
        "{}{:<{}}  {:>7} msgs{} : {}{}\n",
        first ? "topics:       " : "              ", t.topic, width, t.messages,
        rate > 0 ? fmt::format(" @ {:8.3f} Hz", rate) : std::string(13, ' '),
        t.datatype,
        t.connections > 1 ? fmt::format(" ({} connections)", t.connections)
                          : "");
    first = false;
  }
  return 0;
}

}  // namespace pushlab
