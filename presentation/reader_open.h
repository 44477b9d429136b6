// Opening a database, or a catalog of databases (spec/catalog.md), for a
// command that reads it, and reporting a rollback.
//
// A read-only open that rejected a superblock slot holding (or possibly
// holding) a newer commit still shows the older state
// (Database::RejectedNewerState, spec/format.md 6.1). That is damage, never a
// silent answer: the command warns on stderr as soon as it has opened the
// file, goes on to print what the older state holds, and exits 1 (spec/cli.md).
#pragma once

#include <memory>
#include <string>

#include "mocapdb/catalog.h"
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

// Opens `path` read-only, a catalog file as a catalog and anything else as a
// catalog of that one database (Catalog::OpenDatabaseOrCatalog); prints the
// rollback warning of every shard as OpenForReading does.
Result<std::unique_ptr<Catalog>> OpenLibraryForReading(const std::string& command,
                                                       const std::string& path);

// The database to read `key` from: for a database path, that database
// (opened as OpenForReading does); for a catalog, the shard holding `key`, or
// NotFound naming the catalog and the nearest key of the whole library.
Result<std::shared_ptr<const Database>> OpenForReadingKey(const std::string& command,
                                                          const std::string& path,
                                                          std::string_view key);

// The motion `key` of a catalog; NotFound suggests the nearest key of all shards.
Result<MotionRef> FindMotion(const Catalog& catalog, std::string_view key);

// ReadExit over every shard of `catalog`.
int ReadExit(const Catalog& catalog, int exit);

}  // namespace mocapdb::cli
