// mocapdb check: verifies every checksum of a database.
#include <cstdio>
#include <string>
#include <vector>

#include "cli/command.h"
#include "mocapdb/database.h"
#include "mocapdb/pose_index_store.h"
#include "presentation/args.h"
#include "presentation/json.h"
#include "presentation/plural.h"
#include "presentation/terminal_text.h"

namespace mocapdb::cli {
namespace {

constexpr char kUsage[] =
    "usage: mocapdb check DB [--repair] [--json]\n"
    "\n"
    "Verifies the superblocks, the directory, every motion entry, header, chunk\n"
    "and compressed fragment, every skeleton and section. Prints each problem\n"
    "(file offset and structure) or a one-line summary. A damaged superblock is\n"
    "reported with the commit generation it lost; writers refuse such a file.\n"
    "\n"
    "  --repair   give up a damaged superblock's commit: rewrite it with the\n"
    "             intact state (one generation on), then check; only the\n"
    "             superblocks are repaired, damaged motions stay as they are;\n"
    "             a damaged stored pose index is rebuilt from the features\n"
    "  --json     one object: {ok, problems: [text], repaired: [text], motions,\n"
    "             fragments, skeletons, generation} (spec/cli.md)\n"
    "\n"
    "Exit status: 0 if the database is intact, 1 if anything is damaged or it\n"
    "cannot be opened, 2 on a usage error.\n";

void PrintJson(const std::vector<std::string>& problems, const std::vector<std::string>& repaired,
               const DatabaseStats& stats) {
  JsonWriter json;
  json.BeginObject();
  json.Key("ok");
  json.Bool(problems.empty());
  json.Key("problems");
  json.BeginArray();
  for (const std::string& problem : problems) json.String(problem);
  json.EndArray();
  json.Key("repaired");
  json.BeginArray();
  for (const std::string& line : repaired) json.String(line);
  json.EndArray();
  json.Key("motions");
  json.Uint(stats.motion_count);
  json.Key("fragments");
  json.Uint(stats.fragment_count);
  json.Key("skeletons");
  json.Uint(stats.skeleton_count);
  json.Key("generation");
  json.Uint(stats.generation);
  json.EndObject();
  std::printf("%s\n", json.str().c_str());
}

int RunCheck(const std::vector<std::string>& argv) {
  Args args({"repair", "json"}, {});
  if (auto exit = ParseArgsOrExit("check", kUsage, argv, &args)) return *exit;
  if (args.positional().size() != 1) return UsageError("check", "expected DB");
  const bool json = args.Has("json");
  std::vector<std::string> repaired;
  if (args.Has("repair")) {
    if (Status status = Database::RepairSuperblocks(args.positional()[0], &repaired);
        !status.ok()) {
      return Fail("check", status);
    }
    // A damaged stored pose index is derived data: rebuilt from the features.
    auto writer = Database::Open(args.positional()[0], {.read_only = false});
    if (!writer.ok()) return Fail("check", writer.status());
    auto rebuilt = RepairPoseIndex(writer->get());
    if (!rebuilt.ok()) {
      // Damaged features, say: the check below lists them.
      repaired.push_back("the stored pose index could not be rebuilt: " +
                         std::string(rebuilt.status().message()));
    } else if (*rebuilt) {
      repaired.push_back("the stored pose index was damaged: rebuilt from the features");
    }
    writer->reset();
    if (!json) {
      for (const std::string& line : repaired) std::printf("repaired: %s\n", line.c_str());
    }
  }
  auto db = Database::Open(args.positional()[0]);
  if (!db.ok()) return Fail("check", db.status());
  std::vector<std::string> problems;
  Status status = (*db)->Check(&problems);
  if (!status.ok() && problems.empty()) problems.push_back(std::string(status.message()));
  const DatabaseStats stats = (*db)->Stats();
  if (json) PrintJson(problems, repaired, stats);
  if (!problems.empty()) {
    if (!json) {
      for (const std::string& problem : problems) std::printf("%s\n", Printable(problem).c_str());
    }
    std::fprintf(stderr, "mocapdb check: %zu problems in %s\n", problems.size(),
                 args.positional()[0].c_str());
    return 1;
  }
  if (!json) {
    std::printf("ok: %s, %s, %s verified (generation %llu)\n",
                Counted(stats.motion_count, "motion").c_str(),
                Counted(stats.fragment_count, "fragment").c_str(),
                Counted(stats.skeleton_count, "skeleton").c_str(),
                static_cast<unsigned long long>(stats.generation));
  }
  return 0;
}

}  // namespace

MOCAPDB_COMMAND(check, "check", "verify every checksum of a database", RunCheck);

}  // namespace mocapdb::cli
