#pragma once

#include <filesystem>
#include <string>

namespace pushlab {

// An exclusive lock of a directory while the object lives, by flock() on
// DIR/.pushlab.lock, which holds the holder's pid and name. A second process
// asking for it gets OutputError naming that pid. The kernel releases the lock
// when its holder dies, so the lock file of a killed run never blocks the next.
class DirLock {
 public:
  // `who` names this holder in the message another one gets, e.g.
  // "pushlab batch".
  DirLock(const std::filesystem::path& dir, const std::string& who);
  ~DirLock();
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace pushlab
