#include "cli/catalog_info.h"

#include <cstdio>
#include <map>
#include <vector>

#include "cli/command.h"
#include "cli/progress.h"
#include "mocapdb/catalog.h"
#include "presentation/args.h"
#include "presentation/json.h"
#include "presentation/json_shapes.h"
#include "presentation/plural.h"
#include "presentation/reader_open.h"
#include "presentation/terminal_text.h"

namespace mocapdb::cli {
namespace {

struct ShardSummary {
  uint64_t motions = 0;
  uint64_t frames = 0;
  DatabaseStats stats;
};

}  // namespace

int PrintCatalogInfo(const std::string& path, bool as_json) {
  auto catalog = OpenLibraryForReading("info", path);
  if (!catalog.ok()) return Fail("info", catalog.status());
  std::vector<ShardSummary> shards((*catalog)->shard_count());
  std::map<std::string, uint64_t> layouts;
  ShardSummary total;
  Status damage;
  for (size_t s = 0; s < shards.size(); ++s) {
    const Database& db = (*catalog)->shard(s);
    shards[s].stats = db.Stats();
    Status listed = db.ForEachMotion([&](const MotionRef& motion) {
      ++layouts[LayoutName(motion.layout())];
      ++shards[s].motions;
      shards[s].frames += motion.frame_count();
    });
    if (damage.ok() && !listed.ok()) damage = listed;
    total.motions += shards[s].stats.motion_count;
    total.frames += shards[s].frames;
    total.stats.damaged_motion_count += shards[s].stats.damaged_motion_count;
  }
  if (as_json) {
    JsonWriter json;
    json.BeginObject();
    json.StringField("catalog", (*catalog)->path());
    json.Key("databases");
    json.BeginArray();
    for (size_t s = 0; s < shards.size(); ++s) {
      const CatalogEntry& entry = (*catalog)->entry(s);
      json.BeginObject();
      json.StringField("location", entry.location);
      json.UintField("line", entry.line);
      json.UintField("motions", shards[s].stats.motion_count);
      json.UintField("frames", shards[s].frames);
      json.UintField("damaged", shards[s].stats.damaged_motion_count);
      json.UintField("skeletons", shards[s].stats.skeleton_count);
      json.UintField("file_bytes", shards[s].stats.file_bytes);
      json.UintField("generation", shards[s].stats.generation);
      json.EndObject();
    }
    json.EndArray();
    json.UintField("motions", total.motions);
    json.UintField("frames", total.frames);
    json.UintField("damaged", total.stats.damaged_motion_count);
    json.Key("layouts");
    json.BeginObject();
    for (const auto& [layout, count] : layouts) {
      json.Key(layout);
      json.Uint(count);
    }
    json.EndObject();
    WriteRejectedNewerState(json, (*catalog)->RejectedNewerState());
    json.EndObject();
    std::printf("%s\n", json.str().c_str());
  } else {
    std::printf("catalog: %s\n", Printable((*catalog)->path()).c_str());
    std::printf("databases: %zu\n", shards.size());
    std::printf("motions: %llu (%llu frames)\n", static_cast<unsigned long long>(total.motions),
                static_cast<unsigned long long>(total.frames));
    if (total.stats.damaged_motion_count > 0) {
      std::printf("damaged: %llu (their frames are not counted)\n",
                  static_cast<unsigned long long>(total.stats.damaged_motion_count));
    }
    for (const auto& [layout, count] : layouts) {
      std::printf("layout %s: %s\n", layout.c_str(), Counted(count, "motion").c_str());
    }
    for (size_t s = 0; s < shards.size(); ++s) {
      const CatalogEntry& entry = (*catalog)->entry(s);
      std::printf("  line %u: %s: %s (%llu frames), %s, generation %llu\n", entry.line,
                  Printable(entry.location).c_str(),
                  Counted(shards[s].stats.motion_count, "motion").c_str(),
                  static_cast<unsigned long long>(shards[s].frames),
                  Megabytes(shards[s].stats.file_bytes).c_str(),
                  static_cast<unsigned long long>(shards[s].stats.generation));
    }
  }
  if (!damage.ok()) return Fail("info", damage);
  return ReadExit(**catalog, 0);
}

}  // namespace mocapdb::cli
