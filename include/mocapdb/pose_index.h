// PoseIndex: motion matching over every frame of a database (spec/features.md
// sections 5 and 6). It holds the normalised, weighted features of every
// complete frame of every motion, in bytewise key order, with the bounding
// boxes of blocks of 16 and 64 rows, and answers exact k-nearest queries:
// Search(query, options) returns the k frames of least weighted squared
// distance, ties ordered by key, then frame.
//
// Open it from a Database: it maps the stored index (spec/features.md section
// 7, staged by StagePoseIndex in pose_index_store.h) when that is current, and
// otherwise builds one as Build does from every motion's checked feature
// section, combining their statistics exactly (open_note() says why). Either
// way a motion without features or with stale ones is left out and listed in
// left_out(), and damage (of the stored index or of a feature section) is an
// error naming the file and section. Or build it from features in memory
// (Build, for generated data and tests), which the index then owns. A PoseIndex
// opened from a Database borrows it (and maps its file): the Database must
// outlive it; its phase index (for PoseSearchOptions::filter) is opened by the
// first filtered search.
//
// Thread safety: Search is const and may run on many threads at once.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/database.h"
#include "mocapdb/feature_extractor.h"
#include "mocapdb/feature_schema.h"
#include "mocapdb/feature_store.h"
#include "mocapdb/phase_index.h"
#include "mocapdb/phase_query.h"
#include "mocapdb/status.h"

namespace mocapdb {

namespace internal {
struct PoseIndexStore;  // search/pose_index_section_internal.h: the stored index
}  // namespace internal

struct PoseLocation {
  std::string key;
  uint32_t frame = 0;
};

// Frames of one motion taken out of the search.
struct ExcludedFrames {
  std::string key;
  FrameRange frames;
};

// A segment a search is restricted to (what a PhaseQuery filter becomes).
struct PoseSegment {
  std::string key;
  FrameRange frames;
};

struct PoseSearchOptions {
  size_t k = 1;  // REQUIRES: k >= 1
  // Only frames inside the hits of this query (needs an index opened from a
  // Database with a phase index). Mutually exclusive with `segments`.
  std::optional<PhaseQuery> filter;
  // The filter's evaluation stops at this budget (ResourceExhausted).
  QueryBudget filter_budget;
  // Only frames inside these segments; a frame in several belongs to the first.
  std::optional<std::vector<PoseSegment>> segments;
  std::vector<ExcludedFrames> excluded;
  // Frames this close to the end of a motion's complete run are not returned.
  uint32_t end_margin = 0;
  // With `current`, frame current.frame + 1 of that motion has its cost lowered
  // by continuation_bias (continuing the motion is preferred).
  std::optional<PoseLocation> current;
  float continuation_bias = 0.0f;
  // Stop after this long and return the best found so far, flagged. A budget
  // past the clock's range is no limit; a negative one is no time at all.
  std::optional<std::chrono::microseconds> budget;
};

// The largest continuation bias, either sign: costs are weighted squared
// distances of normalised features, and a bias beyond every cost would only
// make the reported costs meaningless (a bias of 1e30 gave costs of -1e30).
inline constexpr double kMaxContinuationBias = 1e6;

// Ok for a finite bias in [-kMaxContinuationBias, kMaxContinuationBias];
// otherwise InvalidArgument "NAME: ...". Every caller that takes a bias from
// outside (the command's --bias, HTTP's bias=, Python's bias=) checks it here
// before narrowing it to float.
Status CheckContinuationBias(double bias, std::string_view name);

struct PoseMatch {
  std::string_view key;  // borrowed from the index
  uint32_t frame = 0;
  float cost = 0.0f;
  // With a filter or segments: the index of the hit (segment) the frame lies in,
  // and its frames; -1 otherwise.
  int64_t segment = -1;
  FrameRange segment_frames;
};

struct PoseSearchResult {
  std::vector<PoseMatch> matches;  // ascending cost, then key, then frame
  bool budget_exhausted = false;   // true: the scan stopped early, results may not be exact
  uint64_t candidate_frames = 0;   // frames that passed the filter and exclusions
  uint64_t evaluated_frames = 0;   // frames whose cost was computed (the rest were bounded out)
};

// The features of one motion given to Build: `first_complete` and the values
// of its complete frames (complete_count * dimensions, frame-major).
struct PoseIndexMotion {
  std::string key;
  uint32_t first_complete = 0;
  uint32_t complete_count = 0;
  std::span<const float> values;
  std::span<const DimensionStats> stats;  // as stored (section 4.1)
};

// A motion of the Database that Open did not index, and why (spec/features.md
// 4.3: no features, stale, unbindable, too short).
using LeftOutMotion = FeaturelessMotion;

class PoseIndex {
 public:
  static constexpr uint32_t kSmallBlock = 16;
  static constexpr uint32_t kLargeBlock = 64;

  static Result<std::unique_ptr<PoseIndex>> Open(const Database& db);
  // REQUIRES: every motion's spans have the schema's dimensions; keys unique.
  static Result<std::unique_ptr<PoseIndex>> Build(const FeatureSchema& schema,
                                                  std::vector<PoseIndexMotion> motions);
  // Build, with what Open adds: the motions left out and the phase index a
  // filter evaluates (its bytes must outlive the index). For an index over
  // several databases (catalog.h), whose parts CollectMotions reads.
  static Result<std::unique_ptr<PoseIndex>> Build(const FeatureSchema& schema,
                                                  std::vector<PoseIndexMotion> motions,
                                                  std::vector<LeftOutMotion> left_out,
                                                  std::optional<PhaseIndex> phases);
  // Appends the searchable motions of `db` under `schema` (their spans borrow
  // db's map) and the ones left out, as Open reads them; damage is an error.
  static Status CollectMotions(const Database& db, const FeatureSchema& schema,
                               std::vector<PoseIndexMotion>* motions,
                               std::vector<LeftOutMotion>* left_out);
  ~PoseIndex();

  const FeatureSchema& schema() const;
  uint32_t dimensions() const;
  uint64_t frame_count() const;  // complete frames indexed
  size_t motion_count() const;
  // The motions Open left out, by key (bytewise); empty for Build.
  const std::vector<LeftOutMotion>& left_out() const;
  // How Open got the index: empty when it mapped the stored index section
  // (spec/features.md section 7); else why it built the index from every
  // motion's features instead (no stored index, or which motion changed since
  // it was stored) and what to run. Empty for Build.
  const std::string& open_note() const;
  // The combined statistics of dimension d, and the divisor of its feature.
  double mean(uint32_t d) const;
  double scale(uint32_t d) const;
  // Bytes of the normalised features, and of the bounds.
  uint64_t feature_bytes() const;
  uint64_t bound_bytes() const;

  // raw -> normalised and weighted (section 5): what the cost compares.
  // REQUIRES: raw.size() == dimensions().
  std::vector<float> Normalise(std::span<const float> raw) const;
  // The normalised features of a stored frame, exactly as indexed (the query
  // "continue from here"). NotFound for an unknown key, InvalidArgument for an
  // incomplete frame (its samples reach outside the motion).
  Result<std::vector<float>> StoredFeatures(std::string_view key, uint32_t frame) const;

  // The k best frames for the normalised feature vector `query` (dimensions()
  // values, from Normalise or StoredFeatures).
  Result<PoseSearchResult> Search(std::span<const float> query,
                                  const PoseSearchOptions& options) const;
  // The same by evaluating every candidate's cost (no bounds): the reference
  // the tests and benchmarks compare Search with.
  Result<PoseSearchResult> SearchBruteForce(std::span<const float> query,
                                            const PoseSearchOptions& options) const;

 private:
  friend struct internal::PoseIndexStore;
  struct Impl;
  explicit PoseIndex(std::unique_ptr<Impl> impl);
  Result<PoseSearchResult> Run(std::span<const float> query, const PoseSearchOptions& options,
                               bool use_bounds) const;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mocapdb
