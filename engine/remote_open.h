// Opening and refreshing a database read by URL (spec/remote.md): the
// superblocks and the tables an open needs come from the RemoteFile's opening
// round trip. Internal to engine/.
#pragma once

#include <memory>
#include <string>

#include "engine/remote_file.h"
#include "engine/snapshot.h"
#include "mocapdb/database.h"
#include "mocapdb/status.h"

namespace mocapdb::internal {

// The snapshot of the newest usable superblock of `remote` (just opened).
// `previous` (may be null) lends decoded skeletons its blobs share.
Result<std::unique_ptr<Snapshot>> LoadRemoteSnapshot(std::shared_ptr<RemoteFile> remote,
                                                     const Snapshot* previous);

}  // namespace mocapdb::internal
