// mocapdb info: what a database holds, or one motion of it.
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "mocapdb/database.h"
#include "tools/args.h"
#include "tools/command.h"
#include "tools/progress.h"

namespace mocapdb::cli {
namespace {

constexpr char kUsage[] =
    "usage: mocapdb info DB [KEY]\n"
    "\n"
    "Without KEY: the number of motions, skeletons and fragments, the file size,\n"
    "the bytes still referenced (the rest is reclaimed by `mocapdb compact`), the\n"
    "commit generation and how many motions use each layout.\n"
    "With KEY: that motion's frames, frame time, joints, layout (also in the\n"
    "paper's terms), fragment count and skeleton.\n"
    "\n"
    "Exit status: 0 on success, 1 if DB cannot be read or KEY is absent, 2 on a\n"
    "usage error.\n";

int PrintMotion(const Database& db, const std::string& key) {
  auto ref = db.Find(key);
  if (!ref.ok()) return Fail("info", ref.status());
  auto skeleton = db.GetSkeleton(*ref);
  if (!skeleton.ok()) return Fail("info", skeleton.status());
  std::printf("key: %.*s\n", static_cast<int>(ref->key().size()), ref->key().data());
  std::printf("frames: %u\n", ref->frame_count());
  std::printf("frame time: %.9g s\n", ref->frame_time());
  std::printf("joints: %u (%u with position channels)\n", ref->joint_count(), ref->translated_count());
  std::printf("layout: %s (%s%s)\n", LayoutName(ref->layout()).c_str(), PaperName(ref->layout()).c_str(),
              ref->layout().compression == Compression::kZstd ? ", zstd" : "");
  std::printf("fragments: %llu\n", static_cast<unsigned long long>(
                                       FragmentCount(ref->layout(), ref->frame_count(), ref->joint_count())));
  std::printf("skeleton: %u\n", ref->skeleton_id());
  for (size_t j = 0; j < (*skeleton)->joint_count(); ++j) {
    const Joint& joint = (*skeleton)->joint(j);
    std::printf("  %4zu %4d  %s\n", j, joint.parent, joint.name.c_str());
  }
  return 0;
}

int RunInfo(const std::vector<std::string>& argv) {
  Args args({}, {});
  if (auto exit = ParseArgsOrExit("info", kUsage, argv, &args)) return *exit;
  if (args.positional().empty() || args.positional().size() > 2) {
    return UsageError("info", "expected DB [KEY]", kUsage);
  }
  auto db = Database::Open(args.positional()[0]);
  if (!db.ok()) return Fail("info", db.status());
  if (args.positional().size() == 2) return PrintMotion(**db, args.positional()[1]);
  DatabaseStats stats = (*db)->Stats();
  std::map<std::string, uint64_t> layouts;
  uint64_t frames = 0;
  (*db)->ForEachMotion([&](const MotionRef& motion) {
    ++layouts[LayoutName(motion.layout())];
    frames += motion.frame_count();
  });
  std::printf("database: %s\n", (*db)->path().c_str());
  std::printf("motions: %llu (%llu frames)\n", static_cast<unsigned long long>(stats.motion_count),
              static_cast<unsigned long long>(frames));
  std::printf("skeletons: %llu\n", static_cast<unsigned long long>(stats.skeleton_count));
  std::printf("fragments: %llu\n", static_cast<unsigned long long>(stats.fragment_count));
  std::printf("file: %s, live %s\n", Megabytes(stats.file_bytes).c_str(),
              Megabytes(stats.live_bytes).c_str());
  std::printf("generation: %llu\n", static_cast<unsigned long long>(stats.generation));
  for (const auto& [layout, count] : layouts) {
    std::printf("layout %s: %llu motions\n", layout.c_str(), static_cast<unsigned long long>(count));
  }
  return 0;
}

}  // namespace

MOCAPDB_COMMAND(info, "info", "summarize a database or one of its motions", RunInfo);

}  // namespace mocapdb::cli
