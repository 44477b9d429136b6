// mocapdb rm: deletes motions.
#include <cstdio>
#include <string>
#include <vector>

#include "cli/command.h"
#include "mocapdb/database.h"
#include "mocapdb/feature_store.h"
#include "mocapdb/pose_index_store.h"
#include "presentation/args.h"
#include "presentation/plural.h"

namespace mocapdb::cli {
namespace {

constexpr char kUsage[] =
    "usage: mocapdb rm DB KEY...\n"
    "\n"
    "Deletes the motions KEY... from DB in one commit (all or none). A damaged\n"
    "motion can be deleted too. The space is reclaimed by `mocapdb compact`.\n"
    "\n"
    "Exit status: 0 on success, 1 if a KEY is absent or DB cannot be written, 2 on\n"
    "a usage error.\n";

int RunRm(const std::vector<std::string>& argv) {
  Args args({}, {});
  if (auto exit = ParseArgsOrExit("rm", kUsage, argv, &args)) return *exit;
  if (args.positional().size() < 2) return UsageError("rm", "expected DB and KEY");
  auto db = Database::Open(args.positional()[0], {.read_only = false});
  if (!db.ok()) return Fail("rm", db.status());
  for (size_t i = 1; i < args.positional().size(); ++i) {
    if (Status status = (*db)->Delete(args.positional()[i]); !status.ok())
      return Fail("rm", status);
    // Its pose features go in the same commit (spec/features.md section 4).
    if (Status status = DeleteMotionFeatures(db->get(), args.positional()[i]); !status.ok()) {
      return Fail("rm", status);
    }
  }
  if (Status status = (*db)->Commit(); !status.ok()) return Fail("rm", status);
  // The stored pose index without them, in the next commit (spec/features.md 7.3).
  if (auto rebuild = StagePoseIndex(db->get()); !rebuild.ok()) return Fail("rm", rebuild.status());
  if (Status status = (*db)->Commit(); !status.ok()) return Fail("rm", status);
  std::printf("deleted %s\n", Counted(args.positional().size() - 1, "motion").c_str());
  return 0;
}

}  // namespace

MOCAPDB_COMMAND(rm, "rm", "delete motions from a database", RunRm);

}  // namespace mocapdb::cli
