// Opening a database for a command that reads it, and reporting a rollback.
//
// A read-only open that rejected a superblock slot holding (or possibly
// holding) a newer commit still shows the older state
// (Database::RejectedNewerState, spec/format.md 6.1). That is damage, never a
// silent answer: the command warns on stderr as soon as it has opened the
// file, goes on to print what the older state holds, and exits 1 (spec/cli.md).
#pragma once

#include <memory>
#include <string>

#include "mocapdb/database.h"
#include "mocapdb/status.h"

namespace mocapdb::cli {

// Opens `path` read-only. On a rollback, prints one line per rejected slot to
// stderr: "mocapdb COMMAND: warning: PATH: offset ... is lost (the state
// read is generation N); what follows is that older state ...".
Result<std::unique_ptr<Database>> OpenForReading(const std::string& command,
                                                 const std::string& path);

// The exit status of a command that read `db` and would exit with `exit`: 1
// instead of 0 when `db` shows an older state than its file may hold (the
// warning was printed when it was opened).
int ReadExit(const Database& db, int exit);

}  // namespace mocapdb::cli
