#include "pushlab/io/ros_message.h"

#include <fmt/format.h>

#include <cstring>
#include <stdexcept>

#include "pushlab/io/input_error.h"

namespace pushlab {
namespace {

template <typename T>
T load(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));  // the wire is little-endian, as is x86
  return v;
}

double number_of(RosType type, const std::uint8_t* p) {
  switch (type) {
    case RosType::kBool:
    case RosType::kUint8:
      return p[0];
    case RosType::kInt8:
      return load<std::int8_t>(p);
    case RosType::kInt16:
      return load<std::int16_t>(p);
    case RosType::kUint16:
      return load<std::uint16_t>(p);
    case RosType::kInt32:
      return load<std::int32_t>(p);
    case RosType::kUint32:
      return load<std::uint32_t>(p);
    case RosType::kInt64:
      return static_cast<double>(load<std::int64_t>(p));
    case RosType::kUint64:
      return static_cast<double>(load<std::uint64_t>(p));
    case RosType::kFloat32:
      return load<float>(p);
    case RosType::kFloat64:
      return load<double>(p);
    case RosType::kTime:
      return load<std::uint32_t>(p) + 1e-9 * load<std::uint32_t>(p + 4);
    case RosType::kDuration:
      return load<std::int32_t>(p) + 1e-9 * load<std::int32_t>(p + 4);
    default:
      throw std::logic_error("not a number type");
  }
}

}  // namespace

// Walks the bytes in definition order; every read is bounds-checked.
class RosDecoder {
 public:
  RosDecoder(const std::uint8_t* bytes, size_t size, const std::string& where)
      : p_(bytes), end_(bytes + size), begin_(bytes), where_(where) {}

  RosValue message(const RosMsgSpec& spec, int depth) {
    if (depth > 64) fail("nesting deeper than 64 levels");
    RosValue v;
    v.type_ = RosType::kMessage;
    v.spec_ = &spec;
    v.children_.reserve(spec.fields.size());
    for (const RosField& f : spec.fields) {
      v.children_.push_back(field(f, depth));
    }
    return v;
  }

  void check_end() const {
    if (p_ != end_) {
      fail(fmt::format("{} bytes left over after the message", end_ - p_));
    }
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw_in_file(where_, fmt::format("message at byte {} of {}: {}",
                                      p_ - begin_, end_ - begin_, what));
  }

  const std::uint8_t* take(size_t n) {
    if (static_cast<size_t>(end_ - p_) < n) {
      fail(
          fmt::format("needs {} more bytes, has {}; expected the layout of "
                      "the connection's stored definition",
                      n, end_ - p_));
    }
    const std::uint8_t* at = p_;
    p_ += n;
    return at;
  }

  RosValue single(RosType type, const RosMsgSpec* spec, int depth) {
    if (type == RosType::kMessage) return message(*spec, depth + 1);
    RosValue v;
    v.type_ = type;
    if (type == RosType::kString) {
      const std::uint32_t n = load<std::uint32_t>(take(4));
      v.ptr_ = take(n);
      v.count_ = n;
    } else {
      v.ptr_ = take(static_cast<size_t>(ros_type_size(type)));
      v.count_ = 1;
    }
    return v;
  }

  RosValue field(const RosField& f, int depth) {
    if (!f.is_array) return single(f.type, f.message, depth);
    size_t n = f.fixed_length >= 0 ? static_cast<size_t>(f.fixed_length)
                                   : load<std::uint32_t>(take(4));
    RosValue v;
    v.type_ = f.type;
    v.is_array_ = true;
    v.spec_ = f.message;
    const int size = ros_type_size(f.type);
    if (size > 0) {
      if (n > static_cast<size_t>(end_ - p_) / static_cast<size_t>(size)) {
        fail(fmt::format("array '{}' of {} elements runs past the end", f.name,
                         n));
      }
      v.ptr_ = take(n * static_cast<size_t>(size));
      v.count_ = n;
      return v;
    }
    // Each element takes at least one byte: a length beyond the bytes left
    // is damage, not a reason to allocate.
    if (n > static_cast<size_t>(end_ - p_)) {
      fail(fmt::format("array '{}' of {} elements runs past the end", f.name,
                       n));
    }
    v.count_ = n;
    v.children_.reserve(n);
    for (size_t i = 0; i < n; ++i) {
      v.children_.push_back(single(f.type, f.message, depth));
    }
    return v;
  }

  const std::uint8_t* p_;
  const std::uint8_t* end_;
  const std::uint8_t* begin_;
  const std::string& where_;
};

double RosValue::number() const {
  if (is_array_ || type_ == RosType::kString || type_ == RosType::kMessage) {
    throw std::logic_error("RosValue::number on a non-number");
  }
  return number_of(type_, ptr_);
}

long long RosValue::integer() const {
  switch (type_) {
    case RosType::kInt64:
      return load<std::int64_t>(ptr_);
    case RosType::kUint64:
      return static_cast<long long>(load<std::uint64_t>(ptr_));
    case RosType::kFloat32:
    case RosType::kFloat64:
    case RosType::kTime:
    case RosType::kDuration:
      throw std::logic_error("RosValue::integer on a non-integer");
    default:
      return static_cast<long long>(number());
  }
}

long long RosValue::nanoseconds() const {
  if (type_ == RosType::kTime) {
    return load<std::uint32_t>(ptr_) * 1000000000LL +
           load<std::uint32_t>(ptr_ + 4);
  }
  if (type_ == RosType::kDuration) {
    return load<std::int32_t>(ptr_) * 1000000000LL +
           load<std::int32_t>(ptr_ + 4);
  }
  throw std::logic_error("RosValue::nanoseconds on a non-time");
}

std::string_view RosValue::text() const {
  if (type_ != RosType::kString || is_array_) {
    throw std::logic_error("RosValue::text on a non-string");
  }
  return {reinterpret_cast<const char*>(ptr_), count_};
}

const RosValue* RosValue::find(std::string_view name) const {
  if (type_ != RosType::kMessage || is_array_) return nullptr;
  for (size_t i = 0; i < spec_->fields.size(); ++i) {
    if (spec_->fields[i].name == name) return &children_[i];
  }
  return nullptr;
}

const RosValue& RosValue::operator[](std::string_view name) const {
  const RosValue* v = find(name);
  if (!v) {
    throw std::out_of_range(fmt::format("{} has no field '{}'",
                                        spec_ ? spec_->full_name : "value",
                                        std::string(name)));
  }
  return *v;
}

size_t RosValue::size() const { return is_array_ ? count_ : 0; }

double RosValue::number_at(size_t i) const {
  if (!is_array_ || ros_type_size(type_) == 0 || i >= count_) {
    throw std::out_of_range("RosValue::number_at");
  }
  return number_of(type_, ptr_ + i * static_cast<size_t>(ros_type_size(type_)));
}

RosValue decode_ros_message(const RosMsgDefinition& definition,
                            const std::uint8_t* bytes, size_t size,
                            const std::string& where) {
  RosDecoder decoder(bytes, size, where);
  RosValue v = decoder.message(definition.root(), 0);
  decoder.check_end();
  return v;
}

}  // namespace pushlab
