#include "pushlab/io/ros_msg_definition.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <sstream>
#include <unordered_set>

#include "pushlab/io/input_error.h"
#include "pushlab/io/sha256.h"

namespace pushlab {
namespace {

struct Primitive {
  const char* name;
  RosType type;
};

// `byte` and `char` are ROS 1's deprecated aliases of int8 and uint8.
constexpr Primitive kPrimitives[] = {
    {"bool", RosType::kBool},       {"int8", RosType::kInt8},
    {"byte", RosType::kInt8},       {"uint8", RosType::kUint8},
    {"char", RosType::kUint8},      {"int16", RosType::kInt16},
    {"uint16", RosType::kUint16},   {"int32", RosType::kInt32},
    {"uint32", RosType::kUint32},   {"int64", RosType::kInt64},
    {"uint64", RosType::kUint64},   {"float32", RosType::kFloat32},
    {"float64", RosType::kFloat64}, {"string", RosType::kString},
    {"time", RosType::kTime},       {"duration", RosType::kDuration},
};

bool primitive_type(const std::string& name, RosType* type) {
  for (const Primitive& p : kPrimitives) {
    if (name == p.name) {
      *type = p.type;
      return true;
    }
  }
  return false;
}

std::string trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::string package_of(const std::string& full_name) {
  const size_t slash = full_name.find('/');
  return slash == std::string::npos ? "" : full_name.substr(0, slash);
}

bool is_separator(const std::string& line) {
  const std::string t = trim(line);
  return t.size() >= 3 && t.find_first_not_of('=') == std::string::npos;
}

// One block of the text: its type name and its lines.
struct Block {
  std::string name;
  std::vector<std::string> lines;
  long first_line = 1;
};

std::vector<Block> split_blocks(const std::string& datatype,
                                const std::string& text) {
  std::vector<Block> blocks(1);
  blocks[0].name = datatype;
  std::istringstream in(text);
  std::string line;
  long number = 0;
  bool expect_name = false;
  while (std::getline(in, line)) {
    ++number;
    if (is_separator(line)) {
      blocks.emplace_back();
      blocks.back().first_line = number + 1;
      expect_name = true;
      continue;
    }
    const std::string t = trim(line);
    if (expect_name) {
      if (t.empty()) continue;
      if (t.rfind("MSG:", 0) == 0) {
        blocks.back().name = trim(t.substr(4));
        expect_name = false;
        continue;
      }
    }
    blocks.back().lines.push_back(line);
  }
  return blocks;
}

}  // namespace

int ros_type_size(RosType type) {
  switch (type) {
    case RosType::kBool:
    case RosType::kInt8:
    case RosType::kUint8:
      return 1;
    case RosType::kInt16:
    case RosType::kUint16:
      return 2;
    case RosType::kInt32:
    case RosType::kUint32:
    case RosType::kFloat32:
      return 4;
    case RosType::kInt64:
    case RosType::kUint64:
    case RosType::kFloat64:
    case RosType::kTime:
    case RosType::kDuration:
      return 8;
    case RosType::kString:
    case RosType::kMessage:
      return 0;
  }
  return 0;
}

const RosField* RosMsgSpec::field(const std::string& name) const {
  for (const RosField& f : fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

RosMsgDefinition::RosMsgDefinition(const std::string& datatype,
                                   const std::string& text,
                                   const std::string& where) {
  const auto fail = [&](const Block& block, const std::string& what) {
    throw_in_file(where, fmt::format("message definition of {}: {}: {}",
                                     datatype, block.name, what));
  };
  const std::vector<Block> blocks = split_blocks(datatype, text);
  for (const Block& block : blocks) {
    auto spec = std::make_unique<RosMsgSpec>();
    spec->full_name = block.name;
    std::unordered_set<std::string> names;  // a set: definitions may be long
    for (const std::string& raw : block.lines) {
      std::string line = raw;
      const std::string head = trim(line);
      if (head.empty() || head[0] == '#') continue;
      const size_t space = head.find_first_of(" \t");
      if (space == std::string::npos) {
        fail(block, fmt::format("line '{}': expected `type name`", head));
      }
      const std::string type_text = head.substr(0, space);
      std::string rest = trim(head.substr(space + 1));
      const size_t eq = rest.find('=');
      const std::string base = type_text.substr(0, type_text.find('['));
      if (eq != std::string::npos) {
        // A string constant's value runs to the end of the line.
        RosConstant c{type_text, trim(rest.substr(0, eq)), ""};
        std::string value = rest.substr(eq + 1);
        if (base != "string") value = value.substr(0, value.find('#'));
        c.value = trim(value);
        spec->constants.push_back(c);
        continue;
      }
      rest = trim(rest.substr(0, rest.find('#')));
      if (rest.empty() || rest.find_first_of(" \t") != std::string::npos) {
        fail(block, fmt::format("line '{}': expected `type name`", head));
      }
      RosField f;
      f.name = rest;
      f.type_text = type_text;
      const size_t bracket = type_text.find('[');
      if (bracket != std::string::npos) {
        const size_t close = type_text.find(']', bracket);
        if (close != type_text.size() - 1) {
          fail(block,
               fmt::format("type '{}': expected T[] or T[N]", type_text));
        }
        f.is_array = true;
        const std::string n =
            type_text.substr(bracket + 1, close - bracket - 1);
        if (!n.empty()) {
          int length = -1;
          const auto r = std::from_chars(n.data(), n.data() + n.size(), length);
          if (r.ec != std::errc() || r.ptr != n.data() + n.size() ||
              length < 0) {
            fail(block, fmt::format("type '{}': bad array length", type_text));
          }
          f.fixed_length = length;
        }
      }
      if (!primitive_type(base, &f.type)) f.type = RosType::kMessage;
      // Fields are found by name: a second one of a name would be read as
      // the first (genmsg refuses such definitions too).
      if (!names.insert(f.name).second) {
        fail(block, fmt::format("field '{}' is declared twice; expected each "
                                "field name once",
                                f.name));
      }
      spec->fields.push_back(f);
    }
    specs_.push_back(std::move(spec));
  }
  // Resolve message-typed fields: Header is std_msgs/Header, a bare name is
  // in its user's package (or, from loose writers, any package).
  for (size_t b = 0; b < specs_.size(); ++b) {
    RosMsgSpec& spec = *specs_[b];
    for (RosField& f : spec.fields) {
      if (f.type != RosType::kMessage) continue;
      std::string name = f.type_text.substr(0, f.type_text.find('['));
      if (name == "Header") name = "std_msgs/Header";
      if (name.find('/') == std::string::npos) {
        name = package_of(spec.full_name) + "/" + name;
      }
      const RosMsgSpec* found = nullptr;
      for (const auto& other : specs_) {
        if (other->full_name == name) found = other.get();
      }
      if (!found) {
        const std::string bare = name.substr(name.find('/') + 1);
        for (const auto& other : specs_) {
          const std::string& n = other->full_name;
          if (n.substr(n.find('/') + 1) == bare) found = other.get();
        }
      }
      if (!found || found == &spec) {
        fail(blocks[b], fmt::format("field '{}': type {} is not defined in "
                                    "the stored definition",
                                    f.name, name));
      }
      f.message = found;
    }
  }
  root_ = specs_.front().get();
}

std::string RosMsgDefinition::md5_of(
    const RosMsgSpec& spec,
    std::map<const RosMsgSpec*, std::string>& memo) const {
  const auto it = memo.find(&spec);
  if (it != memo.end()) return it->second;
  memo[&spec] = "";  // a cycle gives an empty sum instead of recursion
  std::string text;
  for (const RosConstant& c : spec.constants) {
    text += fmt::format("{} {}={}\n", c.type_text, c.name, c.value);
  }
  for (const RosField& f : spec.fields) {
    if (f.type == RosType::kMessage) {
      text += md5_of(*f.message, memo) + " " + f.name + "\n";
    } else {
      text += f.type_text + " " + f.name + "\n";
    }
  }
  if (!text.empty()) text.pop_back();
  return memo[&spec] = md5_hex(text);
}

std::string RosMsgDefinition::md5sum() const {
  std::map<const RosMsgSpec*, std::string> memo;
  return md5_of(*root_, memo);
}

}  // namespace pushlab
