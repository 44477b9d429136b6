// mocapdb list: the keys of a database.
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "mocapdb/database.h"
#include "tools/args.h"
#include "tools/command.h"
#include "tools/terminal_text.h"

namespace mocapdb::cli {
namespace {

constexpr char kUsage[] =
    "usage: mocapdb list DB\n"
    "\n"
    "Prints every motion of DB sorted by key, one per line: key, frames, joints and\n"
    "layout, separated by tabs.\n"
    "\n"
    "Damaged motion entries are reported on stderr (how many, the first one).\n"
    "\n"
    "Exit status: 0 on success, 1 if DB cannot be read or any entry is damaged\n"
    "(the sound ones are still listed), 2 on a usage error.\n";

int RunList(const std::vector<std::string>& argv) {
  Args args({}, {});
  if (auto exit = ParseArgsOrExit("list", kUsage, argv, &args)) return *exit;
  if (args.positional().size() != 1) return UsageError("list", "expected DB", kUsage);
  auto db = Database::Open(args.positional()[0]);
  if (!db.ok()) return Fail("list", db.status());
  std::map<std::string, std::string> lines;
  Status damage = (*db)->ForEachMotion([&](const MotionRef& motion) {
    lines[std::string(motion.key())] = std::to_string(motion.frame_count()) + "\t" +
                                       std::to_string(motion.joint_count()) + "\t" +
                                       LayoutName(motion.layout());
  });
  for (const auto& [key, line] : lines) {
    std::printf("%s\t%s\n", Printable(key).c_str(), line.c_str());
  }
  if (!damage.ok()) return Fail("list", damage);
  return 0;
}

}  // namespace

MOCAPDB_COMMAND(list, "list", "list the motions of a database", RunList);

}  // namespace mocapdb::cli
