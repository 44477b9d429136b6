// mocapdb relayout: the paper's online change of access mode.
#include <cstdio>
#include <string>
#include <vector>

#include "cli/command.h"
#include "mocapdb/database.h"
#include "presentation/args.h"
#include "presentation/plural.h"

namespace mocapdb::cli {
namespace {

constexpr char kUsage[] =
    "usage: mocapdb relayout DB LAYOUT [KEY...] [--compress C]\n"
    "\n"
    "Rewrites the motions KEY... (default: all) in the access mode LAYOUT (full, frame:P,\n"
    "joint, joint-frame:P, or the paper's names) and compression C (none, zstd,\n"
    "zstd:LEVEL or lossy[:ERROR[:SHELL]] as for import; default none). A lossy\n"
    "motion relaid out lossless keeps its decoded numbers; relaid out lossy, its\n"
    "error adds to the old one. Readers keep reading the old layout until the\n"
    "change commits, then see the new one; the old bytes are reclaimed by\n"
    "`mocapdb compact`.\n"
    "\n"
    "Exit status: 0 on success, 1 if a KEY is absent or DB cannot be written, 2 on\n"
    "a usage error.\n";

// Relayouts are committed in batches, so a large database never holds more
// than this many rewritten motions uncommitted.
constexpr size_t kBatch = 64;

int RunRelayout(const std::vector<std::string>& argv) {
  Args args({}, {"compress"});
  if (auto exit = ParseArgsOrExit("relayout", kUsage, argv, &args)) return *exit;
  if (args.positional().size() < 2) return UsageError("relayout", "expected DB and MODE");
  auto layout = ParseAccessMode(args.positional()[1]);
  if (!layout.ok()) return UsageError("relayout", std::string(layout.status().message()));
  if (Status status = ParseCompression(args.Value("compress").value_or("none"), &*layout);
      !status.ok()) {
    return UsageError("relayout", std::string(status.message()));
  }
  auto db = Database::Open(args.positional()[0], {.read_only = false});
  if (!db.ok()) return Fail("relayout", db.status());
  std::vector<std::string> keys(args.positional().begin() + 2, args.positional().end());
  if (keys.empty()) keys = (*db)->Keys();
  size_t staged = 0;
  for (const std::string& key : keys) {
    if (Status status = (*db)->Relayout(key, *layout); !status.ok())
      return Fail("relayout", status);
    if (++staged % kBatch == 0) {
      if (Status status = (*db)->Commit(); !status.ok()) return Fail("relayout", status);
    }
  }
  if (Status status = (*db)->Commit(); !status.ok()) return Fail("relayout", status);
  std::printf("%s now %s\n", Counted(keys.size(), "motion").c_str(), LayoutName(*layout).c_str());
  return 0;
}

}  // namespace

MOCAPDB_COMMAND(relayout, "relayout", "change the access mode of stored motions online",
                RunRelayout);

}  // namespace mocapdb::cli
