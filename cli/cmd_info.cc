// mocapdb info: what a database holds, or one motion of it.
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "cli/catalog_info.h"
#include "cli/command.h"
#include "cli/progress.h"
#include "mocapdb/database.h"
#include "mocapdb/feature_store.h"
#include "presentation/args.h"
#include "presentation/did_you_mean.h"
#include "presentation/json.h"
#include "presentation/json_shapes.h"
#include "presentation/plural.h"
#include "presentation/reader_open.h"
#include "presentation/terminal_text.h"

namespace mocapdb::cli {
namespace {

constexpr char kUsage[] =
    "usage: mocapdb info DB|CATALOG [KEY] [--json]\n"
    "\n"
    "Without KEY: the number of motions, skeletons and fragments, the file size,\n"
    "the bytes still referenced (the rest is reclaimed by `mocapdb compact`), the\n"
    "commit generation and how many motions use each layout. With --json, one\n"
    "object: {database, motions, frames, damaged, skeletons, fragments,\n"
    "file_bytes, live_bytes, generation, layouts: {layout: motions}}.\n"
    "With KEY: that motion's frames, frame time, joints, layout (also in the\n"
    "paper's terms), fragment count, the warnings the BVH reader gave when it was\n"
    "imported, its skeleton and, for a lossy motion, its error bound and the\n"
    "error measured (max and 99th percentile). With --json, one object: {key,\n"
    "frame_count, joint_count, frame_time, layout, translated_joints, fragments,\n"
    "lossy: {bound, shell, max_error, p99_error, metres_per_unit, inherited} or\n"
    "null, warnings: [text], left_out: why the pose search leaves it out, or null}.\n"
    "The shapes: spec/cli.md.\n"
    "\n"
    "Damaged motion entries are counted (\"damaged: N\") and reported on stderr.\n"
    "\n"
    "Exit status: 0 on success, 1 if DB cannot be read, KEY is absent or any\n"
    "motion entry is damaged, 2 on a usage error.\n";

int PrintMotionJson(const MotionRef& ref, const std::vector<std::string>& warnings,
                    const std::optional<std::string>& left_out,
                    const std::optional<LossyErrorInfo>& lossy) {
  JsonWriter json;
  json.BeginObject();
  WriteMotionHeader(json, ref);
  json.StringField("layout", LayoutName(ref.layout()));
  json.UintField("translated_joints", ref.translated_count());
  json.UintField("fragments", FragmentCount(ref.layout(), ref.frame_count(), ref.joint_count()));
  WriteLossyField(json, lossy);
  json.Key("warnings");
  json.BeginArray();
  for (const std::string& warning : warnings) json.String(warning);
  json.EndArray();
  json.Key("left_out");
  left_out ? json.String(*left_out) : json.Null();
  json.EndObject();
  std::printf("%s\n", json.str().c_str());
  return 0;
}

// `info DB --json` (spec/cli.md).
void PrintDatabaseJson(const Database& db, const DatabaseStats& stats, uint64_t frames,
                       const std::map<std::string, uint64_t>& layouts) {
  JsonWriter json;
  json.BeginObject();
  json.Key("database");
  json.String(db.path());
  json.Key("motions");
  json.Uint(stats.motion_count);
  json.Key("frames");
  json.Uint(frames);
  json.Key("damaged");
  json.Uint(stats.damaged_motion_count);
  json.Key("skeletons");
  json.Uint(stats.skeleton_count);
  json.Key("fragments");
  json.Uint(stats.fragment_count);
  json.Key("file_bytes");
  json.Uint(stats.file_bytes);
  json.Key("live_bytes");
  json.Uint(stats.live_bytes);
  json.Key("generation");
  json.Uint(stats.generation);
  json.Key("layouts");
  json.BeginObject();
  for (const auto& [layout, count] : layouts) {
    json.Key(layout);
    json.Uint(count);
  }
  json.EndObject();
  WriteRejectedNewerState(json, db);
  json.EndObject();
  std::printf("%s\n", json.str().c_str());
}

// "lossy: error at most 0.01 cm (0.000492 units) at 3 cm, measured max ..., p99 ...".
void PrintLossy(const LossyErrorInfo& lossy) {
  auto length = [&](double units) {
    char text[64];
    if (std::isnan(lossy.metres_per_unit)) {
      std::snprintf(text, sizeof text, "%.3g units", units);
    } else {
      std::snprintf(text, sizeof text, "%.3g cm (%.3g units)", units * lossy.metres_per_unit * 100,
                    units);
    }
    return std::string(text);
  };
  std::printf(
      "lossy: virtual vertices at %s from every joint move at most %s%s; measured max %s, "
      "p99 %s\n",
      length(lossy.shell).c_str(), length(lossy.bound).c_str(),
      lossy.inherited ? " (re-encoded from a lossy motion: errors summed)" : "",
      length(lossy.max_error).c_str(), length(lossy.p99_error).c_str());
}

int PrintMotion(const Database& db, const std::string& key, bool as_json) {
  auto ref = FindMotion(db, key);
  if (!ref.ok()) return Fail("info", ref.status());
  auto warnings = db.Warnings(*ref);
  if (!warnings.ok()) return Fail("info", warnings.status());
  auto left_out = WhyNotSearchable(db, *ref);
  if (!left_out.ok()) return Fail("info", left_out.status());
  auto lossy = db.LossyError(*ref);
  if (!lossy.ok()) return Fail("info", lossy.status());
  if (as_json) return PrintMotionJson(*ref, *warnings, *left_out, *lossy);
  auto skeleton = db.GetSkeleton(*ref);
  if (!skeleton.ok()) return Fail("info", skeleton.status());
  std::printf("key: %s\n", Printable(ref->key()).c_str());
  std::printf("frames: %u\n", ref->frame_count());
  std::printf("frame time: %.9g s\n", ref->frame_time());
  std::printf("joints: %u (%u with position channels)\n", ref->joint_count(),
              ref->translated_count());
  std::printf("layout: %s (%s%s)\n", LayoutName(ref->layout()).c_str(),
              PaperName(ref->layout()).c_str(),
              ref->layout().compression == Compression::kZstd    ? ", zstd"
              : ref->layout().compression == Compression::kLossy ? ", lossy"
                                                                 : "");
  if (*lossy) PrintLossy(**lossy);
  std::printf("fragments: %llu\n", static_cast<unsigned long long>(FragmentCount(
                                       ref->layout(), ref->frame_count(), ref->joint_count())));
  std::printf("warnings: %zu\n", warnings->size());
  for (const std::string& warning : *warnings) std::printf("  %s\n", Printable(warning).c_str());
  std::printf("pose search: %s\n",
              *left_out ? ("left out: " + Printable(**left_out)).c_str() : "searchable");
  std::printf("skeleton: %u\n", ref->skeleton_id());
  for (size_t j = 0; j < (*skeleton)->joint_count(); ++j) {
    const Joint& joint = (*skeleton)->joint(j);
    std::printf("  %4zu %4d  %s\n", j, joint.parent, Printable(joint.name).c_str());
  }
  return 0;
}

int RunInfo(const std::vector<std::string>& argv) {
  Args args({"json"}, {});
  if (auto exit = ParseArgsOrExit("info", kUsage, argv, &args)) return *exit;
  if (args.positional().empty() || args.positional().size() > 2) {
    return UsageError("info", "expected DB [KEY]");
  }
  if (IsCatalogFile(args.positional()[0]) && args.positional().size() == 1) {
    return PrintCatalogInfo(args.positional()[0], args.Has("json"));
  }
  // Without KEY this is a database: the key is then not looked up.
  auto db = OpenForReadingKey("info", args.positional()[0],
                              args.positional().size() == 2 ? args.positional()[1] : "");
  if (!db.ok()) return Fail("info", db.status());
  if (args.positional().size() == 2) {
    const int exit = PrintMotion(**db, args.positional()[1], args.Has("json"));
    // Damaged entries elsewhere are reported as `list` reports them.
    const Status damage = (*db)->ForEachMotion([](const MotionRef&) {});
    if (exit == 0 && !damage.ok()) return Fail("info", damage);
    return ReadExit(**db, exit);
  }
  DatabaseStats stats = (*db)->Stats();
  std::map<std::string, uint64_t> layouts;
  uint64_t frames = 0;
  Status damage = (*db)->ForEachMotion([&](const MotionRef& motion) {
    ++layouts[LayoutName(motion.layout())];
    frames += motion.frame_count();
  });
  if (args.Has("json")) {
    PrintDatabaseJson(**db, stats, frames, layouts);
    if (!damage.ok()) return Fail("info", damage);
    return ReadExit(**db, 0);
  }
  std::printf("database: %s\n", (*db)->path().c_str());
  std::printf("motions: %llu (%llu frames)\n", static_cast<unsigned long long>(stats.motion_count),
              static_cast<unsigned long long>(frames));
  if (stats.damaged_motion_count > 0) {
    std::printf("damaged: %llu (their frames are not counted)\n",
                static_cast<unsigned long long>(stats.damaged_motion_count));
  }
  std::printf("skeletons: %llu\n", static_cast<unsigned long long>(stats.skeleton_count));
  std::printf("fragments: %llu\n", static_cast<unsigned long long>(stats.fragment_count));
  std::printf("file: %s, live %s\n", Megabytes(stats.file_bytes).c_str(),
              Megabytes(stats.live_bytes).c_str());
  std::printf("generation: %llu\n", static_cast<unsigned long long>(stats.generation));
  for (const auto& [layout, count] : layouts) {
    std::printf("layout %s: %s\n", layout.c_str(), Counted(count, "motion").c_str());
  }
  if (!damage.ok()) return Fail("info", damage);
  return ReadExit(**db, 0);
}

}  // namespace

MOCAPDB_COMMAND(info, "info", "summarize a database or one of its motions", RunInfo);

}  // namespace mocapdb::cli
