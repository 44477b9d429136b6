// mocapdb shard: splits a database into N databases and the catalog listing them.
#include <cstdio>
#include <string>
#include <vector>

#include "cli/command.h"
#include "mocapdb/database.h"
#include "mocapdb/shard_writer.h"
#include "presentation/args.h"
#include "presentation/terminal_text.h"

namespace mocapdb::cli {
namespace {

constexpr char kUsage[] =
    "usage: mocapdb shard DB --into N --by hash|key-prefix OUTDIR\n"
    "\n"
    "Writes the motions of DB into N new databases OUTDIR/shard-000.mocapdb ...\n"
    "and the catalog OUTDIR/catalog.mocapdb-catalog listing them (spec/catalog.md).\n"
    "Every read command takes the catalog where it takes a database, and answers\n"
    "as DB does. Each motion keeps its layout and warnings, its features are\n"
    "copied as stored, and each shard's phase index holds its keys' phases.\n"
    "\n"
    "  --into N   the number of shards, 1 to 1024\n"
    "  --by hash  a key goes to shard FNV-1a-64(key) mod N (stable everywhere)\n"
    "  --by key-prefix  whole prefixes (the key up to its first '_') in key\n"
    "             order, dealt into N runs of about equal size\n"
    "\n"
    "OUTDIR is created if missing; an existing output file is refused, and a\n"
    "failed run removes what it wrote.\n"
    "\n"
    "Exit status: 0 on success, 1 if DB cannot be read or is damaged, or a shard\n"
    "cannot be written, 2 on a usage error.\n";

int RunShard(const std::vector<std::string>& argv) {
  Args args({}, {"into", "by"});
  if (auto exit = ParseArgsOrExit("shard", kUsage, argv, &args)) return *exit;
  if (args.positional().size() != 2) return UsageError("shard", "expected DB and OUTDIR");
  if (!args.Has("into") || !args.Has("by"))
    return UsageError("shard", "--into and --by are required");
  ShardOptions options;
  auto count = ParseUnsigned(*args.Value("into"), "--into");
  if (!count.ok()) return UsageError("shard", std::string(count.status().message()));
  if (*count == 0 || *count > ShardOptions::kMaxShards) {
    return UsageError("shard", "--into: expected 1 to " + std::to_string(ShardOptions::kMaxShards));
  }
  options.count = static_cast<uint32_t>(*count);
  auto by = ParseShardBy(*args.Value("by"));
  if (!by.ok()) return UsageError("shard", std::string(by.status().message()));
  options.by = *by;
  auto db = Database::Open(args.positional()[0]);
  if (!db.ok()) return Fail("shard", db.status());
  auto catalog = WriteShards(**db, options, args.positional()[1]);
  if (!catalog.ok()) return Fail("shard", catalog.status());
  std::printf("wrote %u shards and %s\n", options.count, Printable(*catalog).c_str());
  return 0;
}

}  // namespace

MOCAPDB_COMMAND(shard, "shard", "split a database into N databases and their catalog", RunShard);

}  // namespace mocapdb::cli
