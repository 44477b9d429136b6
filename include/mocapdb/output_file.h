// Files the program writes for a user (exported BVH, rewritten BVH, a
// synthesized motion) and the temporaries the database replaces itself with
// (compaction): one definition of how a path is checked, how a temporary is
// created beside it and how it takes the path's place.
//
// The rules (spec/limits.md section 7):
// - an output is a regular file: a device, FIFO, socket or directory at the
//   path is refused (InvalidArgument naming the path and what it is), never
//   replaced, written into or opened;
// - a symbolic link at the path is followed: its final target is replaced and
//   the link stays;
// - an existing file is replaced only with `overwrite` (the command's
//   --force); without it the final step is link(2), which fails if a file
//   appeared meanwhile, so a concurrent creation is never overwritten either;
// - a path naming one of `protected_files` (the open database: same device
//   and inode) is refused even with `overwrite`;
// - the bytes go to a temporary created in the target's own directory with
//   O_CREAT | O_EXCL | O_NOFOLLOW (a name nobody can have planted a link at),
//   are fsync'ed and then renamed (or linked) over the target, and the
//   directory is fsync'ed: a reader sees the old file or the new one;
// - a new file gets mode 0666 minus the umask; a replaced file keeps its
//   mode and (where permitted) its owner and group;
// - on every error the temporary is removed.
#pragma once

#include <sys/types.h>

#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/status.h"

namespace mocapdb {

struct OutputFileOptions {
  bool overwrite = false;                    // replace an existing regular file
  std::vector<std::string> protected_files;  // never written, even with overwrite
};

// What a checked output path resolves to.
struct OutputTarget {
  std::string path;     // the path to replace (symbolic links resolved)
  bool exists = false;  // a regular file is there now
  mode_t mode = 0;      // its permission bits, when it exists
  uid_t owner = 0;
  gid_t group = 0;
};

// Applies the rules above to `path` without writing anything.
Result<OutputTarget> CheckOutputPath(const std::string& path, const OutputFileOptions& options);

// Writes `bytes` to `path` by the rules above.
Status WriteOutputFile(const std::string& path, std::string_view bytes,
                       const OutputFileOptions& options);

// A temporary file created beside a target (same directory, so a rename is
// atomic), removed on destruction unless Commit() moved it into place.
// Not copyable; movable.
class TemporaryFile {
 public:
  // Creates `.NAME.tmp-XXXXXX` beside `target.path` with O_EXCL | O_NOFOLLOW,
  // read-write, with the target's mode, owner and group when it exists (else
  // 0666 minus the umask).
  static Result<TemporaryFile> CreateBeside(const OutputTarget& target);
  TemporaryFile() = default;
  ~TemporaryFile();
  TemporaryFile(TemporaryFile&& other) noexcept;
  TemporaryFile& operator=(TemporaryFile&& other) noexcept;
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;

  int fd() const { return fd_; }
  const std::string& path() const { return path_; }
  // Gives up the descriptor (the caller closes it); the name is still removed
  // on destruction unless Commit() succeeds.
  int ReleaseDescriptor();
  // Renames the temporary over the target (overwrite) or links it to the
  // target's name (no overwrite: fails if a file is there), then fsyncs the
  // directory. The caller has synced the data first. The descriptor stays
  // open (and keeps any lock taken through it).
  Status Commit(const OutputTarget& target, bool overwrite);

 private:
  int fd_ = -1;
  std::string path_;
};

}  // namespace mocapdb
