// Finding the sessions of an archive, naming them, and sharing them out
// between the jobs of an array (docs/cli.md "pushlab batch").

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <map>
#include <set>

#include "batch.h"
#include "pushlab/io/input_error.h"
#include "usage_error.h"

namespace fs = std::filesystem;

namespace pushlab {
namespace {

// "a/b/c" -> "a__b__c": one folder per session in the report.
std::string id_from_relative(const fs::path& relative) {
  std::string id;
  for (const auto& part : relative) {
    if (!id.empty()) id += "__";
    id += part.string();
  }
  return id;
}

}  // namespace

std::vector<BatchSession> discover_sessions(
    const std::vector<std::string>& roots) {
  std::vector<BatchSession> found;
  std::map<std::string, std::string> dir_of_id;
  for (const std::string& root : roots) {
    std::error_code ec;
    if (!fs::is_directory(root, ec)) {
      throw UsageError(fmt::format("{}: no such directory", root));
    }
    std::vector<fs::path> dirs;
    if (fs::exists(fs::path(root) / "session.yaml")) {
      dirs.push_back(root);
    } else {
      // A session's own sub-folders (frames/, truth/) hold no sessions:
      // the walk does not descend into a session.
      // Archives are often assembled with symbolic links: they are
      // followed, and a directory seen before (a link loop) is not
      // entered again.
      std::set<fs::path> seen{fs::canonical(root, ec)};
      fs::recursive_directory_iterator it(
          root,
          fs::directory_options::skip_permission_denied |
              fs::directory_options::follow_directory_symlink,
          ec),
          end;
      for (; !ec && it != end; it.increment(ec)) {
        if (!it->is_directory(ec)) continue;
        if (!seen.insert(fs::canonical(it->path(), ec)).second) {
          it.disable_recursion_pending();
          continue;
        }
        if (fs::exists(it->path() / "session.yaml")) {
          dirs.push_back(it->path());
          it.disable_recursion_pending();
        }
      }
      if (ec) throw UsageError(fmt::format("{}: {}", root, ec.message()));
    }
    for (const fs::path& dir : dirs) {
      BatchSession s;
      s.dir = dir.lexically_normal().string();
      if (!s.dir.empty() && s.dir.back() == '/') s.dir.pop_back();
      const fs::path relative = fs::path(s.dir).lexically_relative(root);
      s.id = relative.empty() || relative == "."
                 ? fs::path(s.dir).filename().string()
                 : id_from_relative(relative);
      if (s.id.empty() || s.id == "." || s.id == "..") {
        s.id = fs::absolute(s.dir).lexically_normal().filename().string();
      }
      const auto [it, fresh] = dir_of_id.emplace(s.id, s.dir);
      if (!fresh) {
        throw UsageError(fmt::format(
            "sessions {} and {} would both be reported as '{}': give their "
            "common parent directory instead",
            it->second, s.dir, s.id));
      }
      found.push_back(std::move(s));
    }
  }
  if (found.empty()) {
    throw UsageError(
        fmt::format("no session (a directory with session.yaml) under {}",
                    fmt::join(roots, ", ")));
  }
  std::sort(
      found.begin(), found.end(),
      [](const BatchSession& a, const BatchSession& b) { return a.id < b.id; });
  return found;
}

Shard parse_shard(const std::string& text) {
  Shard shard;
  const size_t slash = text.find('/');
  const auto parse = [](std::string_view s, int& v) {
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    return r.ec == std::errc() && r.ptr == s.data() + s.size();
  };
  const std::string_view view(text);
  if (slash == std::string::npos ||
      !parse(view.substr(0, slash), shard.index) ||
      !parse(view.substr(slash + 1), shard.count) || shard.count < 1 ||
      shard.index < 1 || shard.index > shard.count) {
    throw UsageError(fmt::format(
        "--shard: expected i/n with 1 <= i <= n (e.g. 2/3), got '{}'", text));
  }
  return shard;
}

std::vector<BatchSession> shard_sessions(const std::vector<BatchSession>& all,
                                         const Shard& shard) {
  std::vector<BatchSession> mine;
  for (size_t k = shard.index - 1; k < all.size(); k += shard.count) {
    mine.push_back(all[k]);
  }
  return mine;
}

}  // namespace pushlab
