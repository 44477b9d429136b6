// The temporaries killed compactions leave (spec/format.md 7.4): found and
// removed by the next writer. Internal to engine/.
#pragma once

#include <string>

namespace mocapdb::internal {

// Removes every `.NAME.tmp-DIGITS` regular file beside the file `path`
// resolves to (NAME its file name) whose lock no one holds: a compaction
// locks its temporary from its creation to its rename, so an unlocked one
// belongs to a compaction that died.
// REQUIRES: the caller holds the database's write lock (no compaction of it
// is starting). A temporary that cannot be opened or removed is left.
void RemoveStaleTemporaries(const std::string& path);

}  // namespace mocapdb::internal
