#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <vector>

namespace pushlab {

// Builds one ROS 1 serialized message (wiki.ros.org/msg, "serialization"):
// little-endian primitives, strings and variable arrays after a uint32
// length, fixed arrays without one, time as uint32 sec then uint32 nsec.
class RosSerializer {
 public:
  static_assert(std::endian::native == std::endian::little,
                "ROS 1 messages are little-endian; so is this host");

  RosSerializer& u8(std::uint8_t v) { return raw(&v, 1); }
  RosSerializer& i16(std::int16_t v) { return raw(&v, 2); }
  RosSerializer& i32(std::int32_t v) { return raw(&v, 4); }
  RosSerializer& u32(std::uint32_t v) { return raw(&v, 4); }
  RosSerializer& f64(double v) { return raw(&v, 8); }
  RosSerializer& boolean(bool v) { return u8(v ? 1 : 0); }
  RosSerializer& string(std::string_view s) {
    u32(static_cast<std::uint32_t>(s.size()));
    return raw(s.data(), s.size());
  }
  // `ns` since the epoch, >= 0.
  RosSerializer& time_ns(long long ns) {
    u32(static_cast<std::uint32_t>(ns / 1000000000LL));
    return u32(static_cast<std::uint32_t>(ns % 1000000000LL));
  }
  // uint8[]: the length, then the bytes.
  RosSerializer& u8_array(const std::uint8_t* data, size_t size) {
    u32(static_cast<std::uint32_t>(size));
    return raw(data, size);
  }
  RosSerializer& i16_array(const std::vector<std::int16_t>& v) {
    u32(static_cast<std::uint32_t>(v.size()));
    return raw(v.data(), 2 * v.size());
  }
  RosSerializer& f64_array(const std::vector<double>& v) {
    u32(static_cast<std::uint32_t>(v.size()));
    return f64_fixed(v.data(), v.size());
  }
  // float64[N]: no length on the wire.
  RosSerializer& f64_fixed(const double* v, size_t n) { return raw(v, 8 * n); }

  const std::vector<std::uint8_t>& bytes() const { return bytes_; }
  std::vector<std::uint8_t> take() { return std::move(bytes_); }

 private:
  RosSerializer& raw(const void* p, size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    bytes_.insert(bytes_.end(), b, b + n);
    return *this;
  }
  std::vector<std::uint8_t> bytes_;
};

}  // namespace pushlab
