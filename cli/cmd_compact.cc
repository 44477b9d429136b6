// mocapdb compact: rewrites a database with only its live data.
#include <cstdio>
#include <string>
#include <vector>

#include "cli/command.h"
#include "cli/progress.h"
#include "mocapdb/database.h"
#include "presentation/args.h"

namespace mocapdb::cli {
namespace {

constexpr char kUsage[] =
    "usage: mocapdb compact DB\n"
    "\n"
    "Writes the live motions, skeletons and sections of DB to a new file beside it\n"
    "(DB.compact) and renames it over DB. Readers that have DB open keep reading\n"
    "the old file until they refresh. Refused, changing nothing, if DB is damaged\n"
    "(`mocapdb check` lists the problems; `mocapdb rm` removes damaged motions).\n"
    "\n"
    "Exit status: 0 on success, 1 if DB is damaged or cannot be written, 2 on a\n"
    "usage error.\n";

int RunCompact(const std::vector<std::string>& argv) {
  Args args({}, {});
  if (auto exit = ParseArgsOrExit("compact", kUsage, argv, &args)) return *exit;
  if (args.positional().size() != 1) return UsageError("compact", "expected DB");
  auto db = Database::Open(args.positional()[0], {.read_only = false});
  if (!db.ok()) return Fail("compact", db.status());
  uint64_t before = (*db)->Stats().file_bytes;
  if (Status status = (*db)->Compact(); !status.ok()) return Fail("compact", status);
  uint64_t after = (*db)->Stats().file_bytes;
  std::printf("compacted %s: %s -> %s\n", args.positional()[0].c_str(), Megabytes(before).c_str(),
              Megabytes(after).c_str());
  return 0;
}

}  // namespace

MOCAPDB_COMMAND(compact, "compact", "rewrite a database without the space of old versions",
                RunCompact);

}  // namespace mocapdb::cli
