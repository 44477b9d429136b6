// PhaseIndexBuilder: turns phases (the offline, mutable form) into the bytes
// of a compiled phase index (spec/phase-index.md), and back.
//
// Typical use, re-annotating motions of a Database:
//   PhaseIndexBuilder builder;
//   builder.AddIndex(old_index, /*except_keys=*/{"006_02"});   // keep the others
//   for (const AnnotatedPhase& p : parsed.phases) builder.Add("006_02", p);
//   db.PutSection(kPhaseIndexSection, builder.Build());  db.Commit();
// Not thread-safe; one builder per thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <set>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "mocapdb/annotation.h"
#include "mocapdb/phase_index.h"

namespace mocapdb {

class PhaseIndexBuilder {
 public:
  // Adds one phase of motion `key`. REQUIRES: !key.empty(), start_us <= end_us.
  void Add(std::string_view key, std::string_view channel, std::string_view value, int64_t start_us,
           int64_t end_us);
  void Add(std::string_view key, const AnnotatedPhase& phase) {
    Add(key, phase.channel, phase.value, phase.start_us, phase.end_us);
  }
  // Adds every phase of `index` except those of the motions in `except_keys`.
  void AddIndex(const PhaseIndex& index, const std::set<std::string, std::less<>>& except_keys);

  size_t phase_count() const { return phases_.size(); }

  // The encoded index (empty phases give a valid index with no motions).
  std::vector<std::byte> Build() const;

 private:
  struct Phase {
    uint32_t key;
    uint32_t channel;
    uint32_t value;
    int64_t start_us;
    int64_t end_us;
  };
  // Distinct strings of one kind, numbered in first-seen order.
  struct Pool {
    std::unordered_map<std::string, uint32_t> ids;
    std::vector<const std::string*> names;
    uint32_t Intern(std::string_view name);
  };
  Pool keys_, channels_, values_;
  std::vector<Phase> phases_;
};

}  // namespace mocapdb
