#include "presentation/reader_open.h"

#include <cstdio>

#include "presentation/did_you_mean.h"
#include "presentation/terminal_text.h"

namespace mocapdb::cli {
namespace {

void WarnRollback(const std::string& command, const std::vector<std::string>& rejected) {
  for (const std::string& line : rejected) {
    std::fprintf(stderr,
                 "mocapdb %s: warning: %s; what follows is that older state (`mocapdb check "
                 "--repair` gives the newer one up)\n",
                 command.c_str(), PrintableLines(line).c_str());
  }
}

}  // namespace

Result<std::unique_ptr<Database>> OpenForReading(const std::string& command,
                                                 const std::string& path) {
  MOCAPDB_ASSIGN_OR_RETURN(std::unique_ptr<Database> db, Database::Open(path));
  WarnRollback(command, db->RejectedNewerState());
  return db;
}

int ReadExit(const Database& db, int exit) {
  if (exit == 0 && !db.RejectedNewerState().empty()) return 1;
  return exit;
}

Result<std::unique_ptr<Catalog>> OpenLibraryForReading(const std::string& command,
                                                       const std::string& path) {
  MOCAPDB_ASSIGN_OR_RETURN(std::unique_ptr<Catalog> catalog, Catalog::OpenDatabaseOrCatalog(path));
  WarnRollback(command, catalog->RejectedNewerState());
  return catalog;
}

Result<std::shared_ptr<const Database>> OpenForReadingKey(const std::string& command,
                                                          const std::string& path,
                                                          std::string_view key) {
  if (!IsCatalogFile(path)) {
    MOCAPDB_ASSIGN_OR_RETURN(std::unique_ptr<Database> db, OpenForReading(command, path));
    return std::shared_ptr<const Database>(std::move(db));
  }
  MOCAPDB_ASSIGN_OR_RETURN(std::unique_ptr<Catalog> catalog, OpenLibraryForReading(command, path));
  Result<size_t> shard = catalog->ShardOf(key);
  if (!shard.ok() && shard.status().IsNotFound()) {
    return Status::NotFound(std::string(shard.status().message()) +
                            DidYouMean(key, catalog->Keys()));
  }
  if (!shard.ok()) return shard.status();
  return catalog->shared_shard(*shard);
}

Result<MotionRef> FindMotion(const Catalog& catalog, std::string_view key) {
  Result<MotionRef> found = catalog.Find(key);
  if (found.ok() || !found.status().IsNotFound()) return found;
  return Status::NotFound(std::string(found.status().message()) + DidYouMean(key, catalog.Keys()));
}

int ReadExit(const Catalog& catalog, int exit) {
  if (exit == 0 && !catalog.RejectedNewerState().empty()) return 1;
  return exit;
}

}  // namespace mocapdb::cli
