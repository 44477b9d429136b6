#include "presentation/reader_open.h"

#include <cstdio>

#include "presentation/terminal_text.h"

namespace mocapdb::cli {

Result<std::unique_ptr<Database>> OpenForReading(const std::string& command,
                                                 const std::string& path) {
  MOCAPDB_ASSIGN_OR_RETURN(std::unique_ptr<Database> db, Database::Open(path));
  const std::vector<std::string> rejected = db->RejectedNewerState();
  for (const std::string& line : rejected) {
    std::fprintf(stderr,
                 "mocapdb %s: warning: %s; what follows is that older state (`mocapdb check "
                 "--repair` gives the newer one up)\n",
                 command.c_str(), PrintableLines(line).c_str());
  }
  return db;
}

int ReadExit(const Database& db, int exit) {
  if (exit == 0 && !db.RejectedNewerState().empty()) return 1;
  return exit;
}

}  // namespace mocapdb::cli
