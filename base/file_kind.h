// FileKind: how a path that is not a regular file is named in error messages
// ("is a FIFO"), shared by the checked input and output files.
#pragma once

#include <sys/stat.h>

namespace mocapdb::internal {

inline const char* FileKind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

}  // namespace mocapdb::internal
