// The JSON shapes that the command's --json output and the HTTP API
// (spec/http.md) share. Each shape is written here once; `mocapdb query`,
// `select`, `phases`, `inspect` and the server's routes all call these, so a
// shape cannot drift between the two.
#pragma once

#include <optional>
#include <span>
#include <string_view>

#include "mocapdb/database.h"
#include "mocapdb/ground_path.h"
#include "mocapdb/phase_index.h"
#include "mocapdb/phase_query.h"
#include "mocapdb/pose_cost.h"
#include "mocapdb/pose_index.h"
#include "mocapdb/selector.h"
#include "mocapdb/skeleton.h"
#include "presentation/json.h"

namespace mocapdb {
struct MotionRef;
}

namespace mocapdb::cli {

// [x, y, z]
void WriteVec3(JsonWriter& json, const Vec3& v);
// [w, x, y, z]
void WriteQuat(JsonWriter& json, const Quat& q);

// [begin, end]: a half-open frame range as `synthesize --json` prints its
// steps' and segments' frames.
void WriteFrameSpan(JsonWriter& json, const FrameRange& frames);

// {mean, max, end}: a path error (`synthesize --path` and `evaluate --path`).
void WritePathError(JsonWriter& json, const PathError& error);

// The fields key, start_frame, end_frame, distance of a chosen window, inside an
// object the caller opened: `select --json` adds under_threshold and iteration,
// `synthesize --json` its step's fields.
void WriteChoicePlace(JsonWriter& json, const Choice& choice);

// {key, start_ms, end_ms, start_frame, end_frame (null without raw data),
//  phases: [{channel, value, start_ms, end_ms}]}: one line of `query --json`.
void WriteQueryHit(JsonWriter& json, const QueryHit& hit);

// {key (null when none was chosen), start_frame, end_frame, distance,
//  under_threshold, iteration, iterations, abandoned, skipped, budget_exhausted,
//  mode, window, time_us: {query, dtw, get}, choices (k=K only)}: `select --json`.
void WriteSelectionReport(JsonWriter& json, const SelectionReport& report,
                          const SelectOptions& options);

// {"channels": [{"name", "values": {value: count}}]}: `phases --json`, over
// every motion or, with `motion`, that motion's phases only. Channels without a
// phase are left out.
void WritePhaseDictionary(JsonWriter& json, const PhaseIndex& index,
                          std::optional<uint32_t> motion);

// The number of phases of `label` in `motion`, or over every motion without
// it (the counts of WritePhaseDictionary and of `phases`' text form).
uint64_t PhaseCount(const PhaseIndex& index, uint32_t label, std::optional<uint32_t> motion);

// [{name, parent, offset, channels}] in declaration order: `inspect --json`'s
// "joints".
void WriteJoints(JsonWriter& json, const Skeleton& skeleton);

// The fields key, frame_count, joint_count, frame_time of a stored motion,
// inside an object the caller opened: the list and `info DB KEY --json` add
// its layout and lossy (and info its counts, warnings and left_out), `get
// --json` the joints and frames it prints (not the layout: a relayout changes
// no data).
void WriteMotionHeader(JsonWriter& json, const MotionRef& motion);
// {key, frame_count, joint_count, frame_time, layout, lossy}: one motion of the
// list; `lossy` is Database::LossyError's (null when not lossy).
void WriteMotionSummary(JsonWriter& json, const MotionRef& motion,
                        const std::optional<LossyErrorInfo>& lossy);
// The member "lossy": null, or {bound, shell, max_error, p99_error (skeleton
// units), metres_per_unit (null when unknown), inherited} (spec/format.md 3.4.2).
void WriteLossyField(JsonWriter& json, const std::optional<LossyErrorInfo>& lossy);
// The member "rejected_newer_state": [text], inside an object the caller
// opened: Database::RejectedNewerState(), empty unless the state shown is
// older than the file may hold (`list`, `info` and /api/motions).
void WriteRejectedNewerState(JsonWriter& json, const Database& db);
void WriteRejectedNewerState(JsonWriter& json, const std::vector<std::string>& lines);

// The fields of one match of `match --json` and /api/match, inside an object
// the caller opened (so that `--rerank` can add "dtw"): key, frame, cost,
// segment ({index, start_frame, end_frame}, or null without a query).
void WriteMatchFields(JsonWriter& json, const PoseMatch& match);
// [{key, reason}]: motions that cannot be searched (match's and list's
// "left_out", spec/features.md section 4.3).
void WriteLeftOut(JsonWriter& json, std::span<const LeftOutMotion> left_out);

// "cost_parts": {features: [{feature, cost}], groups: [{group, cost}], continuation_bias,
// total}, inside
// a match's object (`match --json`, /api/match): its cost per feature and the
// bias, which sum to total, the cost up to float rounding (spec/features.md 6.2).
// `query` and `options` are the search's.
Status WriteCostParts(JsonWriter& json, const PoseIndex& index, std::span<const float> query,
                      const PoseMatch& match, const PoseSearchOptions& options);

// What follows the "matches" array: time_us {search[, rerank]},
// candidate_frames, evaluated_frames, budget_exhausted, left_out [{key,
// reason}] (the motions the index did not search: PoseIndex::left_out).
void WriteMatchTotals(JsonWriter& json, const PoseSearchResult& result, double search_us,
                      std::optional<double> rerank_us, std::span<const LeftOutMotion> left_out);

}  // namespace mocapdb::cli
