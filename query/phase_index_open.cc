// PhaseIndex::Open lives apart from the decoder so that a program using only
// in-memory indexes (FromBytes) does not link the Database.
#include "mocapdb/database.h"
#include "mocapdb/phase_index.h"

namespace mocapdb {

Result<PhaseIndex> PhaseIndex::Open(const Database& db) {
  // The index borrows the section's bytes in the map: its timing source keeps
  // a hold on the state they belong to (and every copy of the index, a cursor's
  // included, copies that hold), so Refresh or Commit cannot unmap them.
  DatabaseSnapshot snapshot = db.GetSnapshot();
  Result<std::span<const std::byte>> section = db.Section(kPhaseIndexSection, snapshot);
  if (!section.ok()) {
    if (section.status().IsNotFound()) return PhaseIndex();
    return section.status();
  }
  TimingSource timing = [&db, snapshot](std::string_view key) -> std::optional<MotionTiming> {
    Result<MotionRef> motion = db.Find(key, snapshot);
    if (motion.status().IsNotFound()) return std::nullopt;
    if (!motion.ok()) return MotionTiming{.damaged = true};
    return MotionTiming{motion->frame_time(), motion->frame_count()};
  };
  Result<PhaseIndex> index = FromBytes(*section, std::move(timing));
  if (!index.ok()) return index.status().WithContext(db.path());
  return index;
}

}  // namespace mocapdb
