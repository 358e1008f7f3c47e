#include "pushlab/io/output_dir.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <system_error>
#include <utility>
#include <vector>

namespace fs = std::filesystem;

namespace pushlab {
namespace {

// .NAME.pushlab-KIND-PID beside `final`: "new" is a run's staged result,
// "old" the previous result while the fallback of commit() replaces it.
fs::path sibling(const fs::path& final, const char* kind, long pid) {
  return final.parent_path() /
         fmt::format(".{}.pushlab-{}-{}", final.filename().string(), kind, pid);
}

bool other_process_alive(long pid) {
  if (pid == ::getpid()) return false;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

// What a killed run into `final` left beside it: its staged directory is
// removed; the previous result it had renamed away is renamed back when
// `final` is missing (killed between the fallback's two renames), else
// removed. Siblings of runs still alive are left alone.
void recover(const fs::path& final) {
  // fmt, not "." + string: GCC 12 warns on that (PR 105329).
  const std::string prefix =
      fmt::format(".{}.pushlab-", final.filename().string());
  std::vector<std::pair<fs::path, bool>> leftovers;  // path, is "old"
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(final.parent_path(), ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string rest = name.substr(prefix.size());  // KIND-PID
    const bool old = rest.rfind("old-", 0) == 0;
    if (!old && rest.rfind("new-", 0) != 0) continue;
    char* end = nullptr;
    const long pid = std::strtol(rest.c_str() + 4, &end, 10);
    if (*end != '\0' || pid <= 0 || other_process_alive(pid)) continue;
    if (!old && pid == ::getpid()) continue;  // this process's own staging
    leftovers.emplace_back(e.path(), old);
  }
  for (const auto& [path, old] : leftovers) {
    if (old && !fs::exists(fs::symlink_status(final))) {
      fs::rename(path, final, ec);
      if (!ec) continue;
    }
    fs::remove_all(path, ec);
  }
}

// Links every entry of `from` that `to` lacks into `to` (folders entry by
// entry), so that a run keeps the files of the previous result it does not
// write itself.
void keep_previous(const fs::path& from, const fs::path& to) {
  for (const auto& e : fs::directory_iterator(from)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(".pushlab-staging-", 0) == 0) continue;  // pushlab < 0.x
    const fs::path target = to / name;
    const fs::file_status have = fs::symlink_status(target);
    if (e.is_directory() && !e.is_symlink()) {
      if (!fs::exists(have)) fs::create_directory(target, e.path());
      if (fs::is_directory(fs::symlink_status(target))) {
        keep_previous(e.path(), target);
      }
      continue;
    }
    if (fs::exists(have)) continue;  // written anew
    std::error_code ec;
    fs::create_hard_link(e.path(), target, ec);  // a symlink stays a symlink
    if (ec) fs::copy(e.path(), target, fs::copy_options::copy_symlinks);
  }
}

// Removes the empty folders below `dir` (a writer's scratch folders): the
// committed directory holds what was written.
void prune_empty(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_directory() || e.is_symlink()) continue;
    prune_empty(e.path());
    if (fs::is_empty(e.path())) fs::remove(e.path());
  }
}

// Staging directory -> the directory it is named as, for every OutputDir
// of the process (a few per command: kept to the end).
std::vector<std::pair<std::string, std::string>>& staging_names() {
  static std::vector<std::pair<std::string, std::string>> names;
  return names;
}
std::mutex& staging_names_mutex() {
  static std::mutex mutex;
  return mutex;
}
void remember_staging(const std::string& staged, const std::string& named) {
  const std::lock_guard<std::mutex> lock(staging_names_mutex());
  staging_names().emplace_back(staged, named);
}

void write_whole(const fs::path& path, const std::string& text,
                 const std::string& what) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) {
    const int error = errno;
    throw OutputError(fmt::format("{}: cannot write ({}); nothing replaced",
                                  what, std::strerror(error)));
  }
}

}  // namespace

OutputDir::OutputDir(const fs::path& dir) : dir_(dir) {
  std::error_code ec;
  final_ = fs::weakly_canonical(fs::absolute(dir_), ec);
  if (ec) final_ = fs::absolute(dir_).lexically_normal();
  if (final_.filename().empty()) final_ = final_.parent_path();
  if (final_ == final_.root_path()) {
    throw OutputError(fmt::format(
        "{}: the root directory cannot be an output directory", dir_.string()));
  }
  const fs::file_status status = fs::status(final_, ec);
  if (fs::exists(status) && !fs::is_directory(status)) {
    throw OutputError(fmt::format(
        "{}: exists and is not a directory (expected an output directory)",
        dir_.string()));
  }
  fs::create_directories(final_.parent_path(), ec);
  if (ec || !fs::is_directory(final_.parent_path())) {
    throw OutputError(fmt::format("{}: cannot create output directory ({})",
                                  dir_.string(), ec.message()));
  }
  recover(final_);
  staging_ = sibling(final_, "new", ::getpid());
  remember_staging(staging_.string(), dir_.string());
  fs::remove_all(staging_, ec);
  fs::create_directory(staging_, ec);
  if (ec) {
    throw OutputError(fmt::format(
        "{}: cannot write the new output beside it, in {} ({})", dir_.string(),
        final_.parent_path().string(), ec.message()));
  }
}

OutputDir::~OutputDir() {
  std::error_code ec;
  if (!committed_) fs::remove_all(staging_, ec);
}

fs::path OutputDir::path(const std::string& relative) {
  const fs::path p = staging_ / relative;
  fs::create_directories(p.parent_path());
  return p;
}

void OutputDir::write_text(const std::string& relative,
                           const std::string& text) {
  write_whole(path(relative), text, (dir_ / relative).string());
}

void OutputDir::write_pieces(const std::string& relative,
                             const std::function<void(const Put&)>& produce) {
  const std::string what = (dir_ / relative).string();
  std::ofstream out(path(relative), std::ios::binary);
  const auto fail = [&what] {
    const int error = errno;
    throw OutputError(fmt::format("{}: cannot write ({}); nothing replaced",
                                  what, std::strerror(error)));
  };
  if (!out) fail();
  produce([&](const std::string& piece) {
    out << piece;
    if (!out) fail();  // a full disk stops the stream at once
  });
  out.close();
  if (!out) fail();
}

void OutputDir::commit() {
  if (committed_) return;
  prune_empty(staging_);
  if (!fs::exists(fs::symlink_status(final_))) {
    fs::rename(staging_, final_);  // the whole directory at once
    committed_ = true;
    return;
  }
  keep_previous(final_, staging_);
  fs::permissions(staging_, fs::status(final_).permissions());
  // One atomic exchange: NAME is the new result at once and the previous
  // one is under the staging name. A kill right after it leaves that beside
  // the new NAME; the next run into NAME removes it (recover()).
  if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, final_.c_str(),
                  RENAME_EXCHANGE) == 0) {
    committed_ = true;
    std::error_code ec;
    fs::remove_all(staging_, ec);
    return;
  }
  if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP) {
    throw OutputError(fmt::format("{}: cannot put the new output in place ({})",
                                  dir_.string(), std::strerror(errno)));
  }
  // A file system without the exchange: old -> .NAME.pushlab-old-PID,
  // new -> NAME, remove the old. A kill between the two renames leaves no
  // NAME and the previous result under the old name: the next run into NAME
  // renames it back before it starts (recover()). A kill after them leaves
  // the old name beside the new NAME, which the next run removes.
  const fs::path old = sibling(final_, "old", ::getpid());
  fs::rename(final_, old);
  fs::rename(staging_, final_);
  committed_ = true;
  std::error_code ec;
  fs::remove_all(old, ec);
}

void write_file_atomic(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + fmt::format(".tmp-{}", ::getpid());
  try {
    write_whole(tmp, text, path.string());
  } catch (const OutputError&) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  fs::rename(tmp, path);
}

namespace {

// Every `staged` in `message` named as `named`; whether there was one.
bool name_as(std::string& message, const std::string& staged,
             const std::string& named) {
  bool found = false;
  for (size_t at = message.find(staged); at != std::string::npos;
       at = message.find(staged, at + named.size())) {
    message.replace(at, staged.size(), named);
    found = true;
  }
  return found;
}

// write_text's own errors say so already.
std::string with_nothing_replaced(const std::string& message) {
  const std::string tail = "; nothing replaced";
  if (message.size() >= tail.size() &&
      message.compare(message.size() - tail.size(), tail.size(), tail) == 0) {
    return message;
  }
  return message + tail;
}

}  // namespace

std::string name_outputs_as_final(const std::string& message) {
  std::string out = message;
  bool named = false;
  {
    const std::lock_guard<std::mutex> lock(staging_names_mutex());
    for (const auto& [staged, final_name] : staging_names()) {
      named = name_as(out, staged, final_name) || named;
    }
  }
  return named ? with_nothing_replaced(out) : out;
}

std::string OutputDir::as_final(const std::string& message) const {
  std::string out = message;
  name_as(out, staging_.string(), dir_.string());
  return with_nothing_replaced(out);
}

}  // namespace pushlab
