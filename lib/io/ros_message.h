#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "pushlab/io/ros_msg_definition.h"

namespace pushlab {

// One value of a decoded ROS 1 message, read as its stored definition says.
// Scalars, strings and arrays of primitives point into the message's bytes
// (an image's data is not copied): the bytes must outlive the value.
class RosValue {
 public:
  RosType type() const { return type_; }
  bool is_array() const { return is_array_; }

  // A number of any numeric or bool type; time and duration in seconds.
  double number() const;
  long long integer() const;  // integer and bool types only
  // time/duration: nanoseconds since the epoch / in the span.
  long long nanoseconds() const;
  std::string_view text() const;  // string

  // Message: its field `name`; nullptr when the definition has none.
  const RosValue* find(std::string_view name) const;
  // As find(), but throws std::out_of_range naming the field.
  const RosValue& operator[](std::string_view name) const;
  const RosMsgSpec& spec() const { return *spec_; }

  // Array: element count; element i as a value (messages, strings) or as
  // a number (primitives).
  size_t size() const;
  const RosValue& element(size_t i) const { return children_.at(i); }
  double number_at(size_t i) const;
  // Array of primitives: the raw little-endian elements.
  const std::uint8_t* data() const { return ptr_; }
  size_t byte_size() const { return count_ * ros_type_size(type_); }

 private:
  friend class RosDecoder;
  RosType type_ = RosType::kMessage;
  bool is_array_ = false;
  const RosMsgSpec* spec_ = nullptr;
  const std::uint8_t* ptr_ = nullptr;
  size_t count_ = 0;  // elements (arrays), bytes (strings)
  std::vector<RosValue> children_;
};

// Decodes `size` bytes as one message of `definition`'s root type. Throws
// InputError naming `where` when the bytes end before the message does or
// when bytes are left over.
RosValue decode_ros_message(const RosMsgDefinition& definition,
                            const std::uint8_t* bytes, size_t size,
                            const std::string& where);

}  // namespace pushlab
