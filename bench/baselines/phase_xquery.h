// PhaseQuery's conjunctions of conditions as XQuery over ELAN documents stored
// in a BaseX database, the paper's semantic engine (its queries ran in an XML
// database over the ELAN files): the baseline of basex_query_bench.
//
// Documents are stored one per motion, named "<key>.eaf", in key order. A
// condition Channel=value selects the ALIGNABLE_ANNOTATIONs of the TIER whose
// TIER_ID is Channel with that ANNOTATION_VALUE; two conditions join the
// annotations of one document whose intervals intersect by the rule of
// spec/phase-query.md (a shared segment of positive length, or a point within
// the other interval, ends included), the hit being [max(starts), min(ends)].
//
// Times come from ELAN's time slots either
//   - kPrecomputed: resolved once at load (CreateDatabaseXQuery adds START and
//     END attributes, in ms, to every ALIGNABLE_ANNOTATION before the indexes
//     are built), the counterpart of mocapdb annotate resolving them into the
//     phase index; or
//   - kResolvedInQuery: looked up in TIME_ORDER by TIME_SLOT_REF1/2 while the
//     query runs, over the documents as ELAN wrote them.
// Only aligned slots (with TIME_VALUE) are resolved, which is every slot of the
// corpora benchmarked; a document with unaligned slots would give a result
// different from mocapdb's, which the benchmark reports as a failure.
//
// Each hit is one line of text (HitLine), "key start end" then, per
// condition, "channel value start end", times as integers of ms; mocapdb's hits
// are written the same way to compare the two results.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "mocapdb/phase_query.h"

namespace mocapdb::bench {

struct PhaseCondition {
  std::string channel;
  std::string value;
};

enum class SlotTimes { kPrecomputed, kResolvedInQuery };

// The XQuery of the conjunction of `conditions` (one or two) over database
// `database`; `first_only` returns only the first hit in document order
// (head() of the same FLWOR, which BaseX iterates and can stop early).
std::string PhaseXQuery(const std::string& database, const std::vector<PhaseCondition>& conditions,
                        SlotTimes times, bool first_only);

// The XQuery that creates `database` from every *.eaf file in `folder`, in
// file-name order, with BaseX's text, attribute and token indexes; for
// kPrecomputed each document gets START and END attributes (ms) on every
// ALIGNABLE_ANNOTATION, resolved from its time slots as it is stored.
std::string CreateDatabaseXQuery(const std::string& database, const std::filesystem::path& folder,
                                 SlotTimes times);

// A hit as one line in the format of the XQuery results.
std::string HitLine(const QueryHit& hit);

}  // namespace mocapdb::bench
