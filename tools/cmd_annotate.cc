// mocapdb annotate: imports ELAN and ANVIL annotation files into a database's
// phase index.
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "mocapdb/database.h"
#include "mocapdb/annotation_import.h"
#include "tools/args.h"
#include "tools/command.h"

namespace mocapdb::cli {
namespace {

constexpr char kUsage[] =
    "usage: mocapdb annotate DB FILE... [--key K]\n"
    "\n"
    "Reads each annotation file (.eaf: ELAN 2.x to 3.0; .anvil: ANVIL, with the\n"
    "specification it names) and stores its phases in the phase index of DB,\n"
    "creating DB if it does not exist. Each file belongs to a motion key, its file\n"
    "stem (006_02.eaf annotates 006_02); the motion need not have raw data yet.\n"
    "Annotating a motion replaces all of its phases; files given together for one\n"
    "key add up. Every file is read before anything is stored: if one cannot be\n"
    "read, nothing is stored.\n"
    "\n"
    "  --key K   the motion key of every FILE (instead of the file stems)\n"
    "\n"
    "Exit status: 0 on success, 1 if a file or the database cannot be read or\n"
    "written (the message names the file and place), 2 on a usage error.\n";

int RunAnnotate(const std::vector<std::string>& argv) {
  Args args({}, {"key"});
  if (auto exit = ParseArgsOrExit("annotate", kUsage, argv, &args)) return *exit;
  if (args.positional().size() < 2) {
    return UsageError("annotate", "expected DB and at least one FILE", kUsage);
  }
  const std::optional<std::string> key = args.Value("key");
  if (key && key->empty()) return UsageError("annotate", "--key must not be empty", kUsage);

  std::vector<std::pair<std::string, Annotations>> motions;
  for (size_t i = 1; i < args.positional().size(); ++i) {
    const std::string& file = args.positional()[i];
    auto annotations = ReadAnnotationFile(file);
    if (!annotations.ok()) return Fail("annotate", annotations.status());
    motions.emplace_back(key ? *key : MotionKeyOf(file), std::move(*annotations));
  }
  auto db = Database::Open(args.positional()[0], {.read_only = false, .create_if_missing = true});
  if (!db.ok()) return Fail("annotate", db.status());
  if (Status status = StagePhases(db->get(), motions); !status.ok()) {
    return Fail("annotate", status);
  }
  if (Status status = (*db)->Commit(); !status.ok()) return Fail("annotate", status);
  for (size_t i = 0; i < motions.size(); ++i) {
    std::printf("%s: %zu phases on %zu channels -> %s\n", args.positional()[i + 1].c_str(),
                motions[i].second.phases.size(), motions[i].second.channels.size(),
                motions[i].first.c_str());
  }
  return 0;
}

}  // namespace

MOCAPDB_COMMAND(annotate, "annotate", "import ELAN/ANVIL annotations into the phase index",
                RunAnnotate);

}  // namespace mocapdb::cli
