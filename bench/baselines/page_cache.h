// Cold-cache support: drop files from the OS page cache without root, and
// check that the drop worked.
#pragma once

#include <string>
#include <vector>

#include "mocapdb/status.h"

namespace mocapdb::bench {

// Flushes each file (fdatasync) and asks the kernel to drop its cached pages
// (posix_fadvise POSIX_FADV_DONTNEED). Pages mapped by a live mapping stay.
Status DropPageCache(const std::vector<std::string>& files);

// The fraction of the files' pages now in the page cache (mincore), in [0, 1].
Result<double> ResidentFraction(const std::vector<std::string>& files);

// Ok if a cold run in `directory` can be measured: not tmpfs or ramfs (whose
// pages cannot be dropped) and a drop really empties a probe file's pages.
// Otherwise a NotSupported status whose message is the reason.
Status CheckColdRunsPossible(const std::string& directory);

}  // namespace mocapdb::bench
