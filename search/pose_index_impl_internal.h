// The state of a PoseIndex, shared by its construction (pose_index.cc) and its
// search (pose_search.cc), and its stored section (pose_index_section.cc).
// Internal to search/.
#pragma once

#include <algorithm>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/feature_schema.h"
#include "mocapdb/phase_index.h"
#include "mocapdb/pose_index.h"
#include "search/index_array_internal.h"
#include "search/motion_key_table_internal.h"
#include "search/pose_block_tree_internal.h"
#include "search/pose_candidates_internal.h"
#include "search/pose_scan_internal.h"

namespace mocapdb {

struct PoseIndex::Impl {
  FeatureSchema schema;
  uint32_t dims = 0;
  uint32_t stride = 0;
  std::vector<double> mean;
  std::vector<double> scale;
  std::vector<float> root_weight;                // sqrt(weight) of each dimension's feature
  std::vector<internal::IndexedMotion> motions;  // ascending key
  // key -> index into motions (views of their keys: motions is not resized
  // after Build), so that each of many segments is found in O(1).
  internal::MotionKeyTable motion_by_key;
  uint64_t rows = 0;
  internal::IndexArray<float> values;  // rows * stride, normalised and weighted
  internal::IndexArray<float> lo64, hi64;
  internal::BlockTree tree;             // over the 16-row blocks, with their boxes
  std::vector<LeftOutMotion> left_out;  // by key
  // Opened from the stored section: the state whose map the arrays borrow.
  std::optional<DatabaseSnapshot> held;
  std::string open_note;

  // The database's phase index (for PoseSearchOptions::filter), opened by the
  // first filtered search: opening it verifies its section, tens of
  // milliseconds that a search without a filter must not pay. Null `db`
  // (Build): none.
  const Database* db = nullptr;
  mutable std::once_flag phases_once;
  mutable std::optional<PhaseIndex> phases;
  mutable Status phases_status;
  // Ok with the phase index in `phases`, or none there (the database has
  // none); else why it could not be opened.
  Status LoadPhases() const {
    std::call_once(phases_once, [this] {
      if (db == nullptr) return;
      Result<PhaseIndex> opened = PhaseIndex::Open(*db);
      if (opened.ok()) {
        phases.emplace(std::move(*opened));
      } else if (!opened.status().IsNotFound()) {
        phases_status = opened.status();
      }
    });
    return phases_status;
  }

  internal::ScanData scan_data() const {
    return {.stride = stride,
            .rows = values.data(),
            .row_count = rows,
            .lo16 = tree.leaf_lo.data(),
            .hi16 = tree.leaf_hi.data(),
            .slot16 = tree.leaf_slot.data(),
            .lo64 = lo64.data(),
            .hi64 = hi64.data(),
            .tree = &tree};
  }
  // The motion of `key`, or nullptr.
  const internal::IndexedMotion* FindMotion(std::string_view key) const {
    const int64_t m = motion_by_key.Find(key);
    return m < 0 ? nullptr : &motions[m];
  }
  const internal::IndexedMotion& MotionOfRow(uint64_t row) const {
    auto it = std::upper_bound(
        motions.begin(), motions.end(), row,
        [](uint64_t r, const internal::IndexedMotion& m) { return r < m.first_row; });
    return *std::prev(it);
  }
};

}  // namespace mocapdb
