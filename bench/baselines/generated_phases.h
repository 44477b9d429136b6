// The generated phase corpus of the query benchmarks: per motion 40
// back-to-back Dribble phases (ForwardD 60%, BackwardD 20%, StillD 20%), one
// Hand segment inside each (Rhand 2/3, Lhand 1/3) and 20 back-to-back Action
// phases over the same span (10 actions; Shoot rare, 0.75%): 100 phases per
// motion, every time a whole millisecond. Motions are keyed g00000, g00001,
// ... and generated in key order from one seeded sequence, so the first n
// motions of a larger corpus are the corpus of n motions (the scale points of
// basex_query_bench are prefixes of query_bench's 10,000-motion case).
//
// The same phases reach mocapdb either straight into a PhaseIndexBuilder or,
// as ELAN documents (WriteGeneratedElan), through the importer, so an XML
// database can be loaded with exactly what mocapdb indexes.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "mocapdb/annotation.h"
#include "mocapdb/status.h"

namespace mocapdb::bench {

struct GeneratedMotion {
  std::string key;
  Annotations annotations;  // channels Dribble, Hand, Action; phases in the order generated
};

inline constexpr int kGeneratedPhasesPerMotion = 100;

// The first `motions` motions of the corpus.
std::vector<GeneratedMotion> GeneratePhaseCorpus(int motions);

// Writes `motion` as an ELAN 3.0 document to `path`: every phase one
// ALIGNABLE_ANNOTATION on its channel's tier (Hand a child tier of Dribble,
// Included_In), every time slot aligned (TIME_VALUE in ms), slots in time order.
Status WriteGeneratedElan(const GeneratedMotion& motion, const std::filesystem::path& path);

}  // namespace mocapdb::bench
