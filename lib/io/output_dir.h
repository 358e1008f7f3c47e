#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace pushlab {

// An output directory that cannot be created or written into: the path
// given for it is at fault, not the inputs.
class OutputError : public std::runtime_error {
 public:
  explicit OutputError(const std::string& message)
      : std::runtime_error(message) {}
};

// An output directory written transactionally: files go to a staging folder
// inside it and replace the existing ones only on commit(), so a failed
// command leaves nothing half-written. Destroyed uncommitted, it cleans up.
class OutputDir {
 public:
  explicit OutputDir(const std::filesystem::path& dir);
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  // Where to write `relative` (sub-folders are created).
  std::filesystem::path path(const std::string& relative);
  void write_text(const std::string& relative, const std::string& text);
  // Moves every staged file into place.
  void commit();

  const std::filesystem::path& dir() const { return dir_; }
  const std::filesystem::path& staging() const { return staging_; }

 private:
  std::filesystem::path dir_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

// Writes a whole file through a temporary sibling and a rename.
void write_file_atomic(const std::filesystem::path& path,
                       const std::string& text);

}  // namespace pushlab
