#pragma once

// The checks every strict YAML reader of pushlab makes (camera.yaml's ROS
// form, pushlab model's file): a required key, a finite number, a positive
// one, an integer; each failure names the file, the key and the line.

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <string>

#include "pushlab/io/csv_reader.h"
#include "pushlab/io/yaml_error.h"

namespace pushlab {

class YamlReader {
 public:
  explicit YamlReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& key, const YAML::Node& node,
                         const std::string& message) const {
    throw_at_yaml_key(file_, key, node, message);
  }

  // map[name]; `path` is the key as messages show it ("contacts.push_mm").
  YAML::Node required(const YAML::Node& map, const std::string& name,
                      const std::string& path) const {
    const YAML::Node node = map[name];
    if (!node) fail(path, map, "required key is missing");
    return node;
  }

  double number(const YAML::Node& node, const std::string& key) const {
    const auto value =
        node.IsScalar() ? parse_finite_double(node.Scalar()) : std::nullopt;
    if (!value) fail(key, node, "expected a finite number");
    return *value;
  }

  double positive(const YAML::Node& node, const std::string& key) const {
    const double v = number(node, key);
    if (!(v > 0)) fail(key, node, fmt::format("expected > 0, got {}", v));
    return v;
  }

  int integer(const YAML::Node& node, const std::string& key) const {
    const double value = number(node, key);
    if (value != std::floor(value) || std::fabs(value) > 1e9) {
      fail(key, node, fmt::format("expected an integer, got {}", value));
    }
    return static_cast<int>(value);
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

}  // namespace pushlab
