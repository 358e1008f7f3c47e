#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace pushlab {

// The ROS 1 primitive types (ros.org/wiki/msg); Message is any other type.
enum class RosType {
  kBool,
  kInt8,
  kUint8,
  kInt16,
  kUint16,
  kInt32,
  kUint32,
  kInt64,
  kUint64,
  kFloat32,
  kFloat64,
  kString,
  kTime,
  kDuration,
  kMessage,
};

// Bytes of one element on the wire; 0 for string and message (variable).
int ros_type_size(RosType type);

struct RosMsgSpec;

struct RosField {
  std::string name;
  std::string type_text;  // as written, e.g. "int16[]", "Header"
  RosType type = RosType::kMessage;
  bool is_array = false;
  int fixed_length = -1;                // T[N]: N; T[]: -1 (length on the wire)
  const RosMsgSpec* message = nullptr;  // for kMessage, resolved
};

struct RosConstant {
  std::string type_text;
  std::string name;
  std::string value;
};

// One message type of a definition: its fields in wire order.
struct RosMsgSpec {
  std::string full_name;  // "pkg/Type"
  std::vector<RosConstant> constants;
  std::vector<RosField> fields;
  const RosField* field(const std::string& name) const;
};

// A connection's `message_definition` as a bag stores it (the type's own
// text, then each type it uses after a line of '=' and `MSG: pkg/Type`),
// parsed and resolved. Decoding follows these definitions, not compiled-in
// headers, so any layout a recording was made with is read.
class RosMsgDefinition {
 public:
  // Throws InputError naming `where` (file and topic) for a definition that
  // does not parse or uses a type it does not define.
  RosMsgDefinition(const std::string& datatype, const std::string& text,
                   const std::string& where);
  RosMsgDefinition(const RosMsgDefinition&) = delete;
  RosMsgDefinition& operator=(const RosMsgDefinition&) = delete;

  const RosMsgSpec& root() const { return *root_; }
  // The MD5 sum ROS computes for the type (genmsg's rule): equal to the
  // connection's md5sum when the stored definition is the one it was
  // published with.
  std::string md5sum() const;

 private:
  std::string md5_of(const RosMsgSpec& spec,
                     std::map<const RosMsgSpec*, std::string>& memo) const;
  std::vector<std::unique_ptr<RosMsgSpec>> specs_;
  const RosMsgSpec* root_ = nullptr;
};

}  // namespace pushlab
