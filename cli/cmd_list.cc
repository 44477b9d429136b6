// mocapdb list: the keys of a database or a catalog.
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "cli/command.h"
#include "mocapdb/database.h"
#include "mocapdb/feature_store.h"
#include "mocapdb/pose_index_store.h"
#include "presentation/args.h"
#include "presentation/json.h"
#include "presentation/json_shapes.h"
#include "presentation/reader_open.h"
#include "presentation/terminal_text.h"

namespace mocapdb::cli {
namespace {

constexpr char kUsage[] =
    "usage: mocapdb list DB|CATALOG [--json]\n"
    "\n"
    "Prints every motion of DB sorted by key, one per line: key, frames, joints and\n"
    "layout, separated by tabs. With --json, one object: {motions: [{key,\n"
    "frame_count, joint_count, frame_time, layout}], damaged, left_out: [{key,\n"
    "reason}]} (spec/cli.md; the shape of the HTTP API's /api/motions; left_out:\n"
    "the motions the pose search cannot search, and why).\n"
    "\n"
    "Damaged motion entries are reported on stderr (how many, the first one).\n"
    "\n"
    "Exit status: 0 on success, 1 if DB cannot be read or any entry is damaged\n"
    "(the sound ones are still listed), 2 on a usage error.\n";

int RunList(const std::vector<std::string>& argv) {
  Args args({"json"}, {});
  if (auto exit = ParseArgsOrExit("list", kUsage, argv, &args)) return *exit;
  if (args.positional().size() != 1) return UsageError("list", "expected DB");
  auto db = OpenLibraryForReading("list", args.positional()[0]);
  if (!db.ok()) return Fail("list", db.status());
  std::map<std::string, MotionRef> sorted;
  Status damage = (*db)->ForEachMotion(
      [&](const MotionRef& motion) { sorted.emplace(std::string(motion.key()), motion); });
  if (args.Has("json")) {
    JsonWriter json;
    json.BeginObject();
    json.Key("motions");
    json.BeginArray();
    for (const auto& [key, motion] : sorted) {
      // A damaged lossy record leaves the numbers out; the layout still says lossy.
      auto lossy = (*db)->DatabaseOf(motion).LossyError(motion);
      WriteMotionSummary(json, motion, lossy.ok() ? *lossy : std::nullopt);
    }
    json.EndArray();
    json.Key("damaged");
    json.Uint((*db)->Stats().damaged_motion_count);
    WriteRejectedNewerState(json, (*db)->RejectedNewerState());
    auto left_out = LeftOutMotions(**db);
    if (!left_out.ok()) return Fail("list", left_out.status());
    json.Key("left_out");
    WriteLeftOut(json, *left_out);
    json.EndObject();
    std::printf("%s\n", json.str().c_str());
  } else {
    for (const auto& [key, motion] : sorted) {
      std::printf("%s\t%u\t%u\t%s\n", Printable(key).c_str(), motion.frame_count(),
                  motion.joint_count(), LayoutName(motion.layout()).c_str());
    }
  }
  if (!damage.ok()) return Fail("list", damage);
  return ReadExit(**db, 0);
}

}  // namespace

MOCAPDB_COMMAND(list, "list", "list the motions of a database", RunList);

}  // namespace mocapdb::cli
