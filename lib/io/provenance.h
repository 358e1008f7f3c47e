#pragma once

#include <chrono>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace pushlab {

// What every output directory records about how it was made: the pushlab
// version, the command line, each input file with size and SHA-256, the
// options in effect and the wall time.
class Provenance {
 public:
  Provenance(std::string command, std::vector<std::string> argv);

  void add_input(const std::string& path);
  void set_option(const std::string& key, nlohmann::json value);
  // Outputs of earlier stages, e.g. the extract outputs batch reuses.
  void set_extra(const std::string& key, nlohmann::json value);

  // The inputs' digests alone: a key for "unchanged since the last run".
  std::string input_key() const;
  nlohmann::json to_json() const;
  std::string dump() const { return to_json().dump(2) + "\n"; }

 private:
  std::string command_;
  std::vector<std::string> argv_;
  nlohmann::json inputs_ = nlohmann::json::array();
  nlohmann::json options_ = nlohmann::json::object();
  nlohmann::json extra_ = nlohmann::json::object();
  std::chrono::steady_clock::time_point start_;
};

}  // namespace pushlab
