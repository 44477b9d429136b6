// The phase index of a catalog: its shards' indexes merged into one, so that a
// query parses against the names of the whole library and its hits come in
// the order one database gives them.
#include <unordered_map>

#include "catalog/catalog_impl.h"
#include "catalog/parallel_for.h"
#include "query/phase_index_builder.h"

namespace mocapdb {

Result<PhaseIndex> Catalog::Impl::MergePhaseIndexes() const {
  std::vector<Result<PhaseIndex>> indexes(shards.size(), PhaseIndex());
  ParallelFor(shards.size(), [&](size_t s) {
    indexes[s] = PhaseIndex::Open(*shards[s]);
    if (!indexes[s].ok()) {
      indexes[s] = indexes[s].status().WithContext(path + ":" + std::to_string(entries[s].line));
    }
  });
  PhaseIndexBuilder builder;
  std::unordered_map<std::string_view, size_t> shard_of_annotated_key;
  for (size_t s = 0; s < shards.size(); ++s) {
    MOCAPDB_RETURN_IF_ERROR(indexes[s].status());
    const PhaseIndex& index = *indexes[s];
    for (uint32_t m = 0; m < index.motion_count(); ++m) {
      const auto [found, inserted] = shard_of_annotated_key.emplace(index.MotionKey(m), s);
      if (inserted) continue;
      const CatalogEntry& first = entries[found->second];
      return Status::InvalidArgument(path + ": key '" + std::string(found->first) +
                                     "' is annotated in both " + first.location + " (line " +
                                     std::to_string(first.line) + ") and " + entries[s].location +
                                     " (line " + std::to_string(entries[s].line) + ")");
    }
    builder.AddIndex(index, {});
  }
  phase_index_bytes = builder.Build();
  // Frames come from the shard that stores the key, which need not be the
  // one that annotates it.
  TimingSource timing = [this](std::string_view key) -> std::optional<MotionTiming> {
    const auto found = shard_of_key.find(key);
    if (found == shard_of_key.end()) {
      for (const auto& shard : shards) {
        Result<MotionRef> probe = shard->Find(key);
        if (!probe.ok() && !probe.status().IsNotFound()) return MotionTiming{.damaged = true};
      }
      return std::nullopt;
    }
    Result<MotionRef> motion = shards[found->second]->Find(key);
    if (motion.status().IsNotFound()) return std::nullopt;
    if (!motion.ok()) return MotionTiming{.damaged = true};
    return MotionTiming{motion->frame_time(), motion->frame_count()};
  };
  Result<PhaseIndex> merged = PhaseIndex::FromBytes(phase_index_bytes, std::move(timing));
  if (!merged.ok()) return merged.status().WithContext(path + ": the merged phase index");
  return merged;
}

Result<PhaseIndex> Catalog::OpenPhaseIndex() const {
  if (!impl_->is_catalog_file) return PhaseIndex::Open(*impl_->shards[0]);
  std::call_once(impl_->phase_index_once,
                 [&] { impl_->phase_index.emplace(impl_->MergePhaseIndexes()); });
  return *impl_->phase_index;
}

}  // namespace mocapdb
