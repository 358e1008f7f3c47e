#pragma once

#include <filesystem>
#include <functional>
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

// An output directory written transactionally: files go to a new sibling
// directory (.NAME.pushlab-new-PID) and commit() puts it in place of NAME
// with one rename, so a failure, a full disk or a kill -9 leaves the previous
// result whole and no partial file under NAME. Files of the previous NAME
// that this run does not write are kept (linked into the new one). Destroyed
// uncommitted, it removes the sibling.
class OutputDir {
 public:
  explicit OutputDir(const std::filesystem::path& dir);
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  // Where to write `relative` (sub-folders are created).
  std::filesystem::path path(const std::string& relative);
  // Throws OutputError when the text cannot be written whole (disk full).
  void write_text(const std::string& relative, const std::string& text);
  // The same for a file too long to build in memory: `produce` hands each
  // piece, in order, to the function it is given.
  using Put = std::function<void(const std::string&)>;
  void write_pieces(const std::string& relative,
                    const std::function<void(const Put&)>& produce);
  // Puts the staged directory in place of dir().
  void commit();
  // `message` with the staged directory named as dir() and "; nothing
  // replaced": for errors of writers given path() (a full disk).
  std::string as_final(const std::string& message) const;

  // As given (for messages).
  const std::filesystem::path& dir() const { return dir_; }
  const std::filesystem::path& staging() const { return staging_; }

 private:
  std::filesystem::path dir_;
  std::filesystem::path final_;  // dir_ resolved, symlinks followed
  std::filesystem::path staging_;
  bool committed_ = false;
};

// `message` with the staging directory of every OutputDir this process made
// named as its final directory, and "; nothing replaced" where one was: for
// an OutputError that reaches the command's end from a writer given path()
// (a figure on a full disk), after its OutputDir is gone.
std::string name_outputs_as_final(const std::string& message);

// Writes a whole file through a temporary sibling and a rename; throws
// OutputError, leaving `path` as it was, when the file cannot be written.
void write_file_atomic(const std::filesystem::path& path,
                       const std::string& text);

}  // namespace pushlab
