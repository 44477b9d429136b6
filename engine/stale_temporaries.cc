#include "engine/stale_temporaries.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <system_error>

namespace mocapdb::internal {
namespace fs = std::filesystem;

namespace {

// Whether `name` is `.BASE.tmp-` followed by one or more digits (the name
// TemporaryFile::CreateBeside gives).
bool IsTemporaryOf(const std::string& name, const std::string& base) {
  const std::string prefix = "." + base + ".tmp-";
  if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) return false;
  return std::all_of(name.begin() + static_cast<std::ptrdiff_t>(prefix.size()), name.end(),
                     [](unsigned char c) { return std::isdigit(c) != 0; });
}

// Whether the file at `path` can be locked now, i.e. no live compaction holds it.
bool Unlocked(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return false;
  int result;
  do {
    result = ::flock(fd, LOCK_EX | LOCK_NB);
  } while (result != 0 && errno == EINTR);
  ::close(fd);
  return result == 0;
}

}  // namespace

void RemoveStaleTemporaries(const std::string& path) {
  std::error_code ec;
  const fs::path resolved = fs::canonical(path, ec);
  if (ec) return;  // nothing there to tidy: the open reports what is wrong
  const std::string base = resolved.filename().string();
  for (fs::directory_iterator it(resolved.parent_path(), ec), end; !ec && it != end;
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (!IsTemporaryOf(name, base)) continue;
    std::error_code status_error;
    if (!fs::is_regular_file(fs::symlink_status(it->path(), status_error)) || status_error) {
      continue;
    }
    if (!Unlocked(it->path())) continue;
    std::error_code ignored;  // one that cannot be removed is left for the next writer
    fs::remove(it->path(), ignored);
  }
}

}  // namespace mocapdb::internal
