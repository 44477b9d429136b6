// WriteShards: one database split by key into N, with its features and phase
// index, and the catalog listing them.
#include "mocapdb/shard_writer.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "catalog/parallel_for.h"
#include "features/feature_section.h"
#include "mocapdb/catalog.h"
#include "mocapdb/phase_index.h"
#include "query/phase_index_builder.h"

namespace mocapdb {
namespace {

// Staged motions are committed in batches, so a shard of a large library never
// holds its whole content staged at once.
constexpr size_t kMotionsPerCommit = 256;

std::string_view KeyPrefix(std::string_view key) { return key.substr(0, key.find('_')); }

// What one output shard receives.
struct ShardPlan {
  std::string path;
  std::vector<std::string> stored_keys;
};

Status CopyMotion(const Database& source, std::string_view key, Database* shard) {
  MOCAPDB_ASSIGN_OR_RETURN(MotionRef ref, source.Find(key));
  MOCAPDB_ASSIGN_OR_RETURN(Motion motion, source.ReadMotion(ref, {0, ref.frame_count()}));
  MOCAPDB_ASSIGN_OR_RETURN(std::vector<std::string> warnings, source.Warnings(ref));
  MOCAPDB_RETURN_IF_ERROR(shard->Put(key, motion, ref.layout(), false, warnings));
  // Copied byte for byte, not recomputed: features that are stale or absent
  // in the source stay so, and the shards search exactly as the source does.
  const std::string features = FeatureSectionName(key);
  Result<std::span<const std::byte>> bytes = source.Section(features);
  if (bytes.ok()) return shard->PutSection(features, *bytes);
  return bytes.status().IsNotFound() ? Status::Ok() : bytes.status();
}

// The phase index of each shard: the phases of its keys, in one pass over the source's.
std::vector<std::vector<std::byte>> SplitPhaseIndex(
    const PhaseIndex& index, const std::map<std::string_view, uint32_t>& shard_of, uint32_t count) {
  std::vector<PhaseIndexBuilder> builders(count);
  for (uint32_t label = 0; label < index.label_count(); ++label) {
    const std::string_view channel = index.ChannelName(index.LabelChannel(label));
    const std::string_view value = index.LabelValue(label);
    for (uint32_t g = 0; g < index.GroupCount(label); ++g) {
      const std::string_view key = index.MotionKey(index.GroupMotion(label, g));
      PhaseIndexBuilder& builder = builders[shard_of.at(key)];
      const PhaseIndex::IntervalRange range = index.GroupIntervals(label, g);
      for (uint64_t i = range.first; i < range.first + range.count; ++i) {
        const PhaseInterval interval = index.Interval(i);
        builder.Add(key, channel, value, interval.start_us, interval.end_us);
      }
    }
  }
  std::vector<std::vector<std::byte>> bytes;
  for (const PhaseIndexBuilder& builder : builders) bytes.push_back(builder.Build());
  return bytes;
}

Status WriteShard(const Database& source, const ShardPlan& plan,
                  const std::optional<std::vector<std::byte>>& phase_index) {
  MOCAPDB_ASSIGN_OR_RETURN(
      std::unique_ptr<Database> shard,
      Database::Open(plan.path, {.read_only = false, .create_if_missing = true}));
  for (size_t i = 0; i < plan.stored_keys.size(); ++i) {
    MOCAPDB_RETURN_IF_ERROR(CopyMotion(source, plan.stored_keys[i], shard.get()));
    if ((i + 1) % kMotionsPerCommit == 0) MOCAPDB_RETURN_IF_ERROR(shard->Commit());
  }
  Result<std::span<const std::byte>> schema = source.Section(kFeatureSchemaSection);
  if (schema.ok()) {
    MOCAPDB_RETURN_IF_ERROR(shard->PutSection(kFeatureSchemaSection, *schema));
  } else if (!schema.status().IsNotFound()) {
    return schema.status();
  }
  if (phase_index) MOCAPDB_RETURN_IF_ERROR(shard->PutSection(kPhaseIndexSection, *phase_index));
  return shard->Commit();
}

}  // namespace

Result<ShardBy> ParseShardBy(std::string_view text) {
  if (text == "hash") return ShardBy::kHash;
  if (text == "key-prefix") return ShardBy::kKeyPrefix;
  return Status::InvalidArgument("--by: expected hash or key-prefix, got '" + std::string(text) +
                                 "'");
}

uint64_t ShardKeyHash(std::string_view key) {
  uint64_t hash = 0xcbf29ce484222325ull;
  for (const char c : key) {
    hash ^= static_cast<uint8_t>(c);
    hash *= 0x100000001b3ull;
  }
  return hash;
}

std::vector<uint32_t> AssignShards(const std::vector<std::string>& sorted_keys,
                                   const ShardOptions& options) {
  std::vector<uint32_t> shards(sorted_keys.size());
  if (options.by == ShardBy::kHash) {
    for (size_t i = 0; i < sorted_keys.size(); ++i) {
      shards[i] = static_cast<uint32_t>(ShardKeyHash(sorted_keys[i]) % options.count);
    }
    return shards;
  }
  // Keys sharing a prefix need not be adjacent in key order ("006" < "0060_1"
  // < "006_01"), so prefixes are counted first, then dealt out in their order.
  std::map<std::string_view, uint64_t> per_prefix;
  for (const std::string& key : sorted_keys) ++per_prefix[KeyPrefix(key)];
  std::map<std::string_view, uint32_t> shard_of_prefix;
  // A prefix goes where its middle key falls: floor((before + count / 2) * N / all).
  uint64_t before = 0;
  for (const auto& [prefix, count] : per_prefix) {
    shard_of_prefix[prefix] = static_cast<uint32_t>(std::min<uint64_t>(
        options.count - 1, (2 * before + count) * options.count / (2 * sorted_keys.size())));
    before += count;
  }
  for (size_t i = 0; i < sorted_keys.size(); ++i) {
    shards[i] = shard_of_prefix[KeyPrefix(sorted_keys[i])];
  }
  return shards;
}

std::string ShardFileName(uint32_t shard) {
  char name[32];
  std::snprintf(name, sizeof name, "shard-%03u.mocapdb", shard);
  return name;
}

Result<std::string> WriteShards(const Database& source, const ShardOptions& options,
                                const std::string& outdir) {
  if (options.count == 0 || options.count > ShardOptions::kMaxShards) {
    return Status::InvalidArgument("--into: expected 1 to " +
                                   std::to_string(ShardOptions::kMaxShards) + " shards");
  }
  MOCAPDB_RETURN_IF_ERROR(source.ForEachMotion([](const MotionRef&) {}));
  std::optional<PhaseIndex> phases;
  if (Result<std::span<const std::byte>> section = source.Section(kPhaseIndexSection);
      section.ok()) {
    MOCAPDB_ASSIGN_OR_RETURN(phases, PhaseIndex::Open(source));
  } else if (!section.status().IsNotFound()) {
    return section.status();
  }
  const std::vector<std::string> stored = source.Keys();
  std::set<std::string, std::less<>> all_keys(stored.begin(), stored.end());
  for (uint32_t m = 0; phases && m < phases->motion_count(); ++m) {
    all_keys.emplace(phases->MotionKey(m));
  }
  const std::vector<std::string> keys(all_keys.begin(), all_keys.end());
  const std::vector<uint32_t> shard_of = AssignShards(keys, options);

  std::vector<ShardPlan> plans(options.count);
  const std::filesystem::path folder(outdir);
  const std::string catalog_path = (folder / kShardCatalogFileName).string();
  std::vector<std::string> outputs{catalog_path};
  for (uint32_t s = 0; s < options.count; ++s) {
    plans[s].path = (folder / ShardFileName(s)).string();
    outputs.push_back(plans[s].path);
  }
  for (const std::string& path : outputs) {
    if (std::filesystem::exists(path)) {
      return Status::InvalidArgument(path + " exists; shard writes only new files");
    }
  }
  const std::set<std::string, std::less<>> stored_set(stored.begin(), stored.end());
  std::map<std::string_view, uint32_t> shard_of_key;
  for (size_t i = 0; i < keys.size(); ++i) {
    if (stored_set.contains(keys[i])) plans[shard_of[i]].stored_keys.push_back(keys[i]);
    shard_of_key.emplace(keys[i], shard_of[i]);
  }
  std::vector<std::optional<std::vector<std::byte>>> phase_indexes(options.count);
  if (phases) {
    std::vector<std::vector<std::byte>> split =
        SplitPhaseIndex(*phases, shard_of_key, options.count);
    for (uint32_t s = 0; s < options.count; ++s) phase_indexes[s] = std::move(split[s]);
  }
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) return Status::IOError(outdir + ": " + error.message());

  std::vector<Status> results(options.count);
  ParallelFor(options.count, [&](size_t s) {
    results[s] = WriteShard(source, plans[s], phase_indexes[s]).WithContext(plans[s].path);
  });
  std::string text = std::string(kCatalogHeader) + "\n";
  for (uint32_t s = 0; s < options.count; ++s) text += ShardFileName(s) + "\n";
  Status written;
  for (const Status& result : results) {
    if (written.ok()) written = result;
  }
  if (written.ok()) {
    std::ofstream out(catalog_path, std::ios::binary);
    out << text;
    out.close();
    if (!out) written = Status::IOError(catalog_path + ": cannot be written");
  }
  if (!written.ok()) {
    // Every output was new: a failed run leaves nothing behind.
    for (const std::string& path : outputs) std::filesystem::remove(path, error);
    return written;
  }
  return catalog_path;
}

}  // namespace mocapdb
