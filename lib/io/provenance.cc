#include "pushlab/io/provenance.h"

#include <filesystem>

#include "pushlab/io/sha256.h"
#include "pushlab/version.h"

namespace pushlab {

Provenance::Provenance(std::string command, std::vector<std::string> argv)
    : command_(std::move(command)),
      argv_(std::move(argv)),
      start_(std::chrono::steady_clock::now()) {}

void Provenance::add_input(const std::string& path) {
  const FileDigest digest = digest_file(path);
  inputs_.push_back(
      {{"path", path}, {"size", digest.size}, {"sha256", digest.sha256}});
}

void Provenance::set_option(const std::string& key, nlohmann::json value) {
  options_[key] = std::move(value);
}

void Provenance::set_extra(const std::string& key, nlohmann::json value) {
  extra_[key] = std::move(value);
}

std::string Provenance::input_key() const {
  nlohmann::json key = {{"command", command_}, {"options", options_}};
  nlohmann::json digests = nlohmann::json::array();
  for (const auto& input : inputs_) digests.push_back(input["sha256"]);
  key["inputs"] = digests;
  key["version"] = kVersion;
  return sha256_hex(key.dump());
}

nlohmann::json Provenance::to_json() const {
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_)
          .count();
  nlohmann::json j;
  j["pushlab_version"] = kVersion;
  j["git_revision"] = kGitRevision;
  j["command"] = command_;
  j["argv"] = argv_;
  j["inputs"] = inputs_;
  j["options"] = options_;
  if (!extra_.empty()) j["extra"] = extra_;
  j["input_key"] = input_key();
  j["wall_time_s"] = wall_s;
  return j;
}

}  // namespace pushlab
