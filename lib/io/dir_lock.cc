#include "pushlab/io/dir_lock.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "pushlab/io/output_dir.h"

namespace pushlab {

DirLock::DirLock(const std::filesystem::path& dir, const std::string& who) {
  const std::string file = (dir / ".pushlab.lock").string();
  // Close-on-exec: a child (a batch step) must not keep the lock alive
  // after its parent died.
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw OutputError(fmt::format("{}: cannot create the lock file ({})", file,
                                  std::strerror(errno)));
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    // "PID WHO" of the holder.
    char text[256] = {};
    const ssize_t n = ::pread(fd_, text, sizeof text - 1, 0);
    char* end = text;
    const long pid = n > 0 ? std::strtol(text, &end, 10) : 0;
    std::string holder = n > 0 ? std::string(end) : "";
    while (!holder.empty() && std::isspace(holder.back())) holder.pop_back();
    while (!holder.empty() && holder.front() == ' ') holder.erase(0, 1);
    ::close(fd_);
    fd_ = -1;
    throw OutputError(fmt::format(
        "{}: another {} ({}) is writing into this directory; wait for it to "
        "end or give another output directory",
        dir.string(), holder.empty() ? "pushlab" : holder,
        pid > 0 ? fmt::format("pid {}", pid) : std::string("pid unknown")));
  }
  const std::string pid = fmt::format("{} {}\n", ::getpid(), who);
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) !=
                                      static_cast<ssize_t>(pid.size())) {
    // The lock holds without the pid; only the message would lack it.
  }
}

DirLock::~DirLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock
}

}  // namespace pushlab
