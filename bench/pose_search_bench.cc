// Pose search (motion matching, spec/features.md) against its baselines, in one
// run, on features computed by the real pipeline (FK + features):
//
//   BM_Features                      feature extraction (frames/s; the target: >= 1M)
//   BM_PoseIndexBuild/frames:N       PoseIndex::Build over stored features (what Open adds)
//   BM_PoseSearch/bounds/...         PoseIndex::Search, exact (the block tree, spec 6.1)
//   BM_PoseSearch/plain_scan/...     the same candidates, every cost evaluated (the floor)
//   BM_FaissFlat/...                 FAISS IndexFlatL2 (exact), one thread
//   BM_FaissHnsw/...                 FAISS IndexHNSWFlat (M 32, efSearch 64), one thread;
//                                    counters recall_at_1 / recall_at_10 against the exact result
//   BM_Nanoflann/...                 nanoflann kd-tree (leaf 16), exact
//   BM_PoseSearchFiltered/pass:P     frames restricted to segments covering P per mille of 1M
//                                    frames (overlapping, scrambled)
//   BM_PoseSearchCutSegments/L/S     the same 101.5k frames cut into segments of L frames, in
//                                    order or scrambled (S); time_per_candidate_frame counter
//   BM_PoseSearchPhaseFilter/Q       a real PhaseQuery filter on a Database with a phase index
//                                    (32 generated motions, 60k frames), and its hits as segments
//
// Corpora: `frames:N`, generated motions (generated_corpus/: CMU-like skeleton, 120 fps,
// walking-like, 2,000 frames each), queries from frames of 64 motions generated with other seeds;
// `cmu_iclone:1`, the shared CMU iClone BVH files (../shared/data/bvh/cmu-iclone, 99 joints,
// 60 fps), every eighth file by path held out for the queries (skipped without the folder).
//
// The default run stops at 1M frames (HNSW at 50k: its index build at 1M takes minutes).
// MOCAPDB_BENCH_LARGE=1 adds the big cases: BM_PoseSearch (bounds and plain scan) at 10M frames,
// with features computed by the same pipeline (5,320 generated motions; about 2.5 GB while the
// index is built), and BM_FaissHnsw at 1M frames (recall at 1 and 10 against the exact search).
// MOCAPDB_BENCH_CACHE=DIR keeps the HNSW graphs in DIR between runs (BuiltHnsw).
//
// Each iteration is one query, cycling through 2,048 of them (HNSW's recall is measured over all
// of them), normalised with the database's statistics. Every engine indexes the same normalised,
// weighted vectors, so the squared L2 distance is the pose cost.
#include <benchmark/benchmark.h>
#include <faiss/IndexFlat.h>
#include <faiss/IndexHNSW.h>
#include <faiss/index_io.h>
#include <omp.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <nanoflann.hpp>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "format/checksum.h"
#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/annotation_import.h"
#include "mocapdb/bvh_reader.h"
#include "mocapdb/database.h"
#include "mocapdb/feature_extractor.h"
#include "mocapdb/feature_store.h"
#include "mocapdb/phase_query.h"
#include "mocapdb/pose_index.h"

namespace mocapdb {
namespace {

constexpr uint32_t kFramesPerMotion = 2000;
constexpr size_t kQueries = 2048;

// The complete frames of one motion as rows of the index.
struct IndexedSpan {
  std::string key;
  uint64_t first_row = 0;
  uint32_t first_frame = 0;
  uint32_t rows = 0;
};

struct Corpus {
  std::unique_ptr<PoseIndex> index;
  std::vector<std::vector<float>> queries;  // normalised
  // frame_count x dims, the index's rows, for the baselines (MatrixOf; not built for the 10M
  // case, which runs PoseIndex alone).
  mutable std::vector<float> matrix;
  std::vector<IndexedSpan> motions;  // in index (key) order
  uint32_t dims = 0;

  // The (key, frame) of index row `row`.
  std::pair<std::string, uint32_t> Location(uint64_t row) const {
    auto it = std::upper_bound(motions.begin(), motions.end(), row,
                               [](uint64_t r, const IndexedSpan& m) { return r < m.first_row; });
    --it;
    return {it->key, it->first_frame + static_cast<uint32_t>(row - it->first_row)};
  }
};

std::vector<MotionFeatures> Extract(uint32_t motions, uint64_t seed_base) {
  auto skeleton = synth::CmuLikeSkeleton();
  FeatureSchema schema = FeatureSchema::Default();
  std::vector<MotionFeatures> out;
  for (uint32_t i = 0; i < motions; ++i) {
    Motion motion = synth::GenerateMotion(skeleton, kFramesPerMotion, seed_base + i);
    auto features = ExtractFeatures(schema, motion, "bench");
    if (!features.ok()) std::abort();
    out.push_back(std::move(*features));
  }
  return out;
}

// What PoseIndex::Build takes: the complete frames of each of `features`.
std::vector<PoseIndexMotion> IndexInput(const std::vector<std::string>& keys,
                                        const std::vector<MotionFeatures>& features) {
  std::vector<PoseIndexMotion> in;
  for (size_t i = 0; i < features.size(); ++i) {
    const MotionFeatures& f = features[i];
    const size_t first = size_t{f.first_complete} * f.dimensions;
    in.push_back({keys[i], f.first_complete, f.complete_count,
                  std::span<const float>(f.values).subspan(first, size_t{f.complete_count} * 27),
                  f.stats});
  }
  return in;
}

std::vector<std::string> GeneratedKeys(uint32_t motions) {
  std::vector<std::string> keys;
  for (uint32_t i = 0; i < motions; ++i) {
    char key[32];
    std::snprintf(key, sizeof key, "m%06u", i);
    keys.push_back(key);
  }
  return keys;
}

// Generated motions for about `frames` complete frames (2,000 - 120 each: the
// 1 s trajectory sample).
uint32_t MotionsFor(int64_t frames) { return static_cast<uint32_t>((frames + 1879) / 1880); }

// The index over `features` (keyed by `keys`), and queries from `held_out`.
std::unique_ptr<Corpus> IndexedCorpus(const std::vector<std::string>& keys,
                                      const std::vector<MotionFeatures>& features,
                                      const std::vector<MotionFeatures>& held_out) {
  auto c = std::make_unique<Corpus>();
  auto index = PoseIndex::Build(FeatureSchema::Default(), IndexInput(keys, features));
  if (!index.ok()) std::abort();
  c->index = std::move(*index);
  c->dims = c->index->dimensions();
  std::vector<size_t> order(keys.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return keys[a] < keys[b]; });
  uint64_t row = 0;
  for (size_t i : order) {
    c->motions.push_back({keys[i], row, features[i].first_complete, features[i].complete_count});
    row += features[i].complete_count;
  }
  for (size_t q = 0; q < kQueries; ++q) {
    const MotionFeatures& f = held_out[q % held_out.size()];
    const uint32_t frame = f.first_complete + static_cast<uint32_t>((q * 131) % f.complete_count);
    c->queries.push_back(c->index->Normalise(f.frame(frame)));
  }
  return c;
}

// The shared CMU iClone files (99 joints, 60 fps): every eighth, by path, held
// out for the queries; nullptr without ../shared/data.
std::unique_ptr<Corpus> CmuIcloneCorpus() {
  const std::filesystem::path dir = [] {
    const char* env = std::getenv("MOCAPDB_DATA");
    return std::filesystem::path(env ? env : MOCAPDB_SHARED_DATA) / "bvh" / "cmu-iclone";
  }();
  std::error_code error;
  if (!std::filesystem::is_directory(dir, error)) return nullptr;
  std::vector<std::filesystem::path> paths;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    if (entry.path().extension() == ".bvh") paths.push_back(entry.path());
  }
  std::sort(paths.begin(), paths.end());
  const FeatureSchema schema = FeatureSchema::Default();
  std::vector<std::string> keys;
  std::vector<MotionFeatures> features, held_out;
  for (size_t i = 0; i < paths.size(); ++i) {
    // A file that does not read or bind is left out of the corpus, said so.
    auto document = ReadBvhFile(paths[i].string());
    if (!document.ok()) {
      std::fprintf(stderr, "pose_search_bench: left out: %s\n",
                   document.status().ToString().c_str());
      continue;
    }
    auto f = ExtractFeatures(schema, document->motion, paths[i].string());
    if (!f.ok()) {
      std::fprintf(stderr, "pose_search_bench: left out: %s\n", f.status().ToString().c_str());
      continue;
    }
    if (f->complete_count == 0) continue;  // too short for the trajectory samples
    if (i % 8 == 7) {
      held_out.push_back(std::move(*f));
    } else {
      keys.push_back(std::filesystem::relative(paths[i], dir).string());
      features.push_back(std::move(*f));
    }
  }
  if (features.empty() || held_out.empty()) return nullptr;
  return IndexedCorpus(keys, features, held_out);
}

// Corpus `id`: kCmuIclone, or that many frames of generated motions.
constexpr int64_t kCmuIclone = 1;

const Corpus* CorpusOf(int64_t id) {
  static std::map<int64_t, std::unique_ptr<Corpus>> cache;
  if (auto it = cache.find(id); it != cache.end()) return it->second.get();
  std::unique_ptr<Corpus>& slot = cache[id];
  if (id == kCmuIclone) {
    slot = CmuIcloneCorpus();
    return slot.get();
  }
  const uint32_t motions = MotionsFor(id);
  slot = IndexedCorpus(GeneratedKeys(motions), Extract(motions, 1000), Extract(64, 900000));
  return slot.get();
}

// The corpus of the benchmark's second argument, or nullptr after skipping
// the benchmark (no shared data).
const Corpus* CorpusFor(benchmark::State& state) {
  const Corpus* c = CorpusOf(state.range(1));
  if (c == nullptr) state.SkipWithError("no BVH files under ../shared/data/bvh/cmu-iclone");
  return c;
}

const std::vector<float>& MatrixOf(const Corpus& c) {
  if (!c.matrix.empty()) return c.matrix;
  for (const IndexedSpan& m : c.motions) {
    for (uint32_t f = m.first_frame; f < m.first_frame + m.rows; ++f) {
      auto row = c.index->StoredFeatures(m.key, f);
      if (!row.ok()) std::abort();
      c.matrix.insert(c.matrix.end(), row->begin(), row->end());
    }
  }
  return c.matrix;
}

void Report(benchmark::State& state, const Corpus& c) {
  state.counters["frames"] = static_cast<double>(c.index->frame_count());
  state.SetItemsProcessed(state.iterations());
}

void BM_PoseSearch(benchmark::State& state, bool bounds) {
  const Corpus* corpus = CorpusFor(state);
  if (corpus == nullptr) return;
  const Corpus& c = *corpus;
  PoseSearchOptions options;
  options.k = state.range(0);
  size_t q = 0;
  uint64_t evaluated = 0;
  for (auto _ : state) {
    auto result = bounds ? c.index->Search(c.queries[q++ % kQueries], options)
                         : c.index->SearchBruteForce(c.queries[q++ % kQueries], options);
    evaluated += result->evaluated_frames;
    benchmark::DoNotOptimize(result->matches.data());
  }
  Report(state, c);
  state.counters["evaluated_share"] =
      static_cast<double>(evaluated) / state.iterations() / c.index->frame_count();
  state.counters["index_bytes_per_frame"] =
      static_cast<double>(c.index->bound_bytes()) / c.index->frame_count();
  state.counters["feature_bytes_per_frame"] =
      static_cast<double>(c.index->feature_bytes()) / c.index->frame_count();
}

void BM_FaissFlat(benchmark::State& state) {
  const Corpus* corpus = CorpusFor(state);
  if (corpus == nullptr) return;
  const Corpus& c = *corpus;
  omp_set_num_threads(1);
  faiss::IndexFlatL2 index(c.dims);
  index.add(static_cast<faiss::Index::idx_t>(c.index->frame_count()), MatrixOf(c).data());
  const faiss::Index::idx_t k = state.range(0);
  std::vector<float> distances(k);
  std::vector<faiss::Index::idx_t> labels(k);
  size_t q = 0;
  for (auto _ : state) {
    index.search(1, c.queries[q++ % kQueries].data(), k, distances.data(), labels.data());
    benchmark::DoNotOptimize(labels.data());
  }
  Report(state, c);
}

// The file format's checksum of the matrix's bytes: names the cached graph of
// these exact rows.
uint64_t MatrixFingerprint(const std::vector<float>& matrix) {
  return Checksum64(matrix.data(), matrix.size() * sizeof(float), ChecksumSeed::kSection);
}

// The HNSW graph over the corpus's rows. Building it at 1M rows takes minutes
// on one thread, so with MOCAPDB_BENCH_CACHE=DIR it is written to DIR once,
// named by the rows' fingerprint and the parameters, and read back after.
std::unique_ptr<faiss::IndexHNSWFlat> BuiltHnsw(const Corpus& c) {
  const std::vector<float>& matrix = MatrixOf(c);
  std::string cached;
  if (const char* dir = std::getenv("MOCAPDB_BENCH_CACHE"); dir && *dir) {
    char name[96];
    std::snprintf(name, sizeof name, "/hnsw-M32-efc64-%llu-%016llx.faiss",
                  static_cast<unsigned long long>(c.index->frame_count()),
                  static_cast<unsigned long long>(MatrixFingerprint(matrix)));
    cached = std::string(dir) + name;
    std::error_code error;
    if (std::filesystem::is_regular_file(cached, error)) {
      // A damaged or foreign file is rebuilt over, said so.
      try {
        std::unique_ptr<faiss::Index> read(faiss::read_index(cached.c_str()));
        if (auto* hnsw = dynamic_cast<faiss::IndexHNSWFlat*>(read.get());
            hnsw != nullptr &&
            hnsw->ntotal == static_cast<faiss::Index::idx_t>(matrix.size() / c.dims)) {
          read.release();
          return std::unique_ptr<faiss::IndexHNSWFlat>(hnsw);
        }
        std::fprintf(stderr, "%s: not this corpus's HNSW graph; rebuilding it\n", cached.c_str());
      } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: %s; rebuilding it\n", cached.c_str(), e.what());
      }
    }
  }
  auto index = std::make_unique<faiss::IndexHNSWFlat>(c.dims, 32);
  index->hnsw.efConstruction = 64;
  index->add(static_cast<faiss::Index::idx_t>(c.index->frame_count()), matrix.data());
  if (!cached.empty()) {
    // Written beside and renamed over, so that a run stopped mid-write leaves no torn graph.
    const std::string partial = cached + ".partial";
    try {
      faiss::write_index(index.get(), partial.c_str());
      std::filesystem::rename(partial, cached);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: not cached: %s\n", cached.c_str(), e.what());
    }
  }
  return index;
}

void BM_FaissHnsw(benchmark::State& state) {
  const Corpus* corpus = CorpusFor(state);
  if (corpus == nullptr) return;
  const Corpus& c = *corpus;
  omp_set_num_threads(1);
  static std::map<uint64_t, std::unique_ptr<faiss::IndexHNSWFlat>> built;
  auto& index = built[state.range(1)];
  if (!index) index = BuiltHnsw(c);
  index->hnsw.efSearch = 64;
  const faiss::Index::idx_t k = state.range(0);
  std::vector<float> distances(k);
  std::vector<faiss::Index::idx_t> labels(k);
  // Recall against the exact search, over all queries, outside the timing.
  double hit1 = 0, hit10 = 0;
  for (size_t q = 0; q < kQueries; ++q) {
    std::vector<float> d10(10);
    std::vector<faiss::Index::idx_t> l10(10);
    index->search(1, c.queries[q].data(), 10, d10.data(), l10.data());
    PoseSearchOptions options;
    options.k = 10;
    auto exact = c.index->Search(c.queries[q], options);
    std::set<std::pair<std::string, uint32_t>> truth;
    for (const PoseMatch& m : exact->matches) truth.insert({std::string(m.key), m.frame});
    auto location = [&](faiss::Index::idx_t row) { return c.Location(static_cast<uint64_t>(row)); };
    hit1 += location(l10[0]) == std::pair<std::string, uint32_t>{std::string(exact->matches[0].key),
                                                                 exact->matches[0].frame};
    for (faiss::Index::idx_t row : l10) hit10 += truth.count(location(row)) / 10.0;
  }
  size_t q = 0;
  for (auto _ : state) {
    index->search(1, c.queries[q++ % kQueries].data(), k, distances.data(), labels.data());
    benchmark::DoNotOptimize(labels.data());
  }
  Report(state, c);
  state.counters["recall_at_1"] = hit1 / kQueries;
  state.counters["recall_at_10"] = hit10 / kQueries;
}

struct MatrixAdaptor {
  const Corpus* c;
  size_t kdtree_get_point_count() const { return c->index->frame_count(); }
  float kdtree_get_pt(size_t row, size_t d) const { return c->matrix[row * c->dims + d]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};
using KdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, MatrixAdaptor>,
                                        MatrixAdaptor, -1, size_t>;

void BM_Nanoflann(benchmark::State& state) {
  const Corpus* corpus = CorpusFor(state);
  if (corpus == nullptr) return;
  const Corpus& c = *corpus;
  static std::map<uint64_t, std::pair<std::unique_ptr<MatrixAdaptor>, std::unique_ptr<KdTree>>>
      built;
  auto& slot = built[state.range(1)];
  if (!slot.second) {
    MatrixOf(c);
    slot.first = std::make_unique<MatrixAdaptor>(MatrixAdaptor{&c});
    slot.second = std::make_unique<KdTree>(static_cast<int>(c.dims), *slot.first,
                                           nanoflann::KDTreeSingleIndexAdaptorParams(16));
    slot.second->buildIndex();
  }
  const size_t k = state.range(0);
  std::vector<size_t> labels(k);
  std::vector<float> distances(k);
  size_t q = 0;
  for (auto _ : state) {
    slot.second->knnSearch(c.queries[q++ % kQueries].data(), k, labels.data(), distances.data());
    benchmark::DoNotOptimize(labels.data());
  }
  Report(state, c);
}

// Searches `options` over the 1M frames, cycling through the queries, with the
// candidate frames, the segments and the CPU time per candidate frame.
void RunSegmentSearch(benchmark::State& state, const Corpus& c, const PoseSearchOptions& options,
                      size_t segments) {
  size_t q = 0;
  uint64_t candidates = 0;
  for (auto _ : state) {
    auto result = c.index->Search(c.queries[q++ % kQueries], options);
    candidates += result->candidate_frames;
    benchmark::DoNotOptimize(result->matches.data());
  }
  Report(state, c);
  state.counters["candidate_frames"] = static_cast<double>(candidates) / state.iterations();
  state.counters["segments"] = static_cast<double>(segments);
  state.counters["time_per_candidate_frame"] = benchmark::Counter(
      static_cast<double>(candidates), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// Segments of 200 frames at scattered starts until they sum to `per_mille` of
// the 1M frames. The motion is (i * 7) mod 532: only 76 motions, so at 1000 per
// mille 5,000 segments pile about 66 on each and their union is 131k frames.
void BM_PoseSearchFiltered(benchmark::State& state) {
  const Corpus& c = *CorpusOf(1000000);
  const uint64_t per_mille = state.range(0);
  std::vector<PoseSegment> segments;
  const uint32_t motions = static_cast<uint32_t>(c.index->motion_count());
  const uint64_t wanted = c.index->frame_count() * per_mille / 1000;
  for (uint64_t covered = 0, i = 0; covered < wanted; ++i) {
    char key[32];
    std::snprintf(key, sizeof key, "m%06u", static_cast<uint32_t>((i * 7) % motions));
    uint32_t start = static_cast<uint32_t>((i * 613) % 1600);
    segments.push_back({key, {start, start + 200}});
    covered += 200;
  }
  PoseSearchOptions options;
  options.segments = segments;
  RunSegmentSearch(state, c, options, segments.size());
}

// The same 101.5k frames (every 10th motion's whole complete run) cut into
// segments of `segment_frames`: 54 segments of 2000 frames, or 20, 100 or 500 a
// motion; in ascending order (grouped by motion, as a PhaseQuery's hits come)
// or `scrambled` (a fixed shuffle). The scan's work is the same in every case;
// what changes is the preparation per segment.
void BM_PoseSearchCutSegments(benchmark::State& state) {
  const Corpus& c = *CorpusOf(1000000);
  const uint32_t length = static_cast<uint32_t>(state.range(0));
  std::vector<PoseSegment> segments;
  for (uint32_t m = 0; m < c.index->motion_count(); m += 10) {
    char key[32];
    std::snprintf(key, sizeof key, "m%06u", m);
    for (uint32_t start = 0; start < kFramesPerMotion; start += length) {
      segments.push_back({key, {start, std::min(start + length, kFramesPerMotion)}});
    }
  }
  if (state.range(1) != 0) {
    std::mt19937_64 rng(15);
    std::shuffle(segments.begin(), segments.end(), rng);
  }
  PoseSearchOptions options;
  options.segments = segments;
  RunSegmentSearch(state, c, options, segments.size());
}

// A real Database of 32 generated motions of 2,000 frames (60.2k complete
// frames) with their features and generated ELAN phases (the CMU subject 6
// tiers), in the temporary directory; the PoseIndex opened from it.
struct PhaseCorpus {
  std::unique_ptr<Database> db;
  std::unique_ptr<PoseIndex> index;
  std::optional<PhaseIndex> phases;
  std::vector<std::vector<float>> queries;
};

Status BuildPhaseCorpus(PhaseCorpus* c) {
  const auto dir = std::filesystem::temp_directory_path() / "mocapdb-pose-filter-bench";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "phases.mocap").string();
  std::filesystem::remove(path);
  {
    MOCAPDB_ASSIGN_OR_RETURN(auto db,
                             Database::Open(path, {.read_only = false, .create_if_missing = true}));
    MOCAPDB_RETURN_IF_ERROR(StageFeatureSchema(db.get(), FeatureSchema::Default()));
    std::vector<std::pair<std::string, Annotations>> phases;
    auto skeleton = synth::CmuLikeSkeleton();
    for (uint32_t i = 0; i < 32; ++i) {
      char key[32];
      std::snprintf(key, sizeof key, "m%06u", i);
      Motion motion = synth::GenerateMotion(skeleton, kFramesPerMotion, 1000 + i);
      MOCAPDB_RETURN_IF_ERROR(db->Put(key, motion, Layout{}));
      MOCAPDB_RETURN_IF_ERROR(StageMotionFeatures(db.get(), key, motion, FeatureSchema::Default()));
      const auto eaf = dir / (std::string(key) + ".eaf");
      std::string text = synth::GenerateElan(key, kFramesPerMotion, motion.frame_time, i);
      if (std::FILE* f = std::fopen(eaf.string().c_str(), "wb")) {
        std::fwrite(text.data(), 1, text.size(), f);
        std::fclose(f);
      }
      MOCAPDB_ASSIGN_OR_RETURN(Annotations annotations, ReadAnnotationFile(eaf));
      std::filesystem::remove(eaf);
      phases.emplace_back(key, std::move(annotations));
    }
    MOCAPDB_RETURN_IF_ERROR(StagePhases(db.get(), phases));
    MOCAPDB_RETURN_IF_ERROR(db->Commit());
  }
  MOCAPDB_ASSIGN_OR_RETURN(c->db, Database::Open(path));
  MOCAPDB_ASSIGN_OR_RETURN(c->index, PoseIndex::Open(*c->db));
  MOCAPDB_ASSIGN_OR_RETURN(PhaseIndex phases, PhaseIndex::Open(*c->db));
  c->phases.emplace(std::move(phases));
  for (const MotionFeatures& f : Extract(64, 900000)) {
    c->queries.push_back(c->index->Normalise(f.frame(f.first_complete + f.complete_count / 2)));
  }
  return Status::Ok();
}

const PhaseCorpus& ThePhaseCorpus() {
  static PhaseCorpus corpus;
  if (!corpus.index) {
    if (Status built = BuildPhaseCorpus(&corpus); !built.ok()) {
      std::fprintf(stderr, "pose_search_bench: %s\n", built.ToString().c_str());
      std::exit(1);
    }
  }
  return corpus;
}

// A real PhaseQuery filter (options.filter: the query evaluated, its hits
// made segments, then the scan) against the same hits given as segments
// (`as_segments`: the search without the query's evaluation).
void BM_PoseSearchPhaseFilter(benchmark::State& state, const char* text, bool as_segments) {
  const PhaseCorpus& c = ThePhaseCorpus();
  auto query = PhaseQuery::Parse(text, *c.phases);
  if (!query.ok()) std::abort();
  auto hits = Evaluate(*c.phases, *query);
  if (!hits.ok()) std::abort();
  PoseSearchOptions options;
  if (as_segments) {
    options.segments.emplace();
    for (const QueryHit& hit : *hits) {
      options.segments->push_back({std::string(hit.key), {*hit.start_frame, *hit.end_frame}});
    }
  } else {
    options.filter = *query;
  }
  size_t q = 0;
  uint64_t candidates = 0;
  for (auto _ : state) {
    auto result = c.index->Search(c.queries[q++ % c.queries.size()], options);
    if (!result.ok()) std::abort();
    candidates += result->candidate_frames;
    benchmark::DoNotOptimize(result->matches.data());
  }
  state.counters["frames"] = static_cast<double>(c.index->frame_count());
  state.counters["candidate_frames"] = static_cast<double>(candidates) / state.iterations();
  state.counters["segments"] = static_cast<double>(hits->size());
  state.counters["time_per_candidate_frame"] = benchmark::Counter(
      static_cast<double>(candidates), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_Features(benchmark::State& state) {
  auto skeleton = synth::CmuLikeSkeleton();
  Motion motion = synth::GenerateMotion(skeleton, 20000, 77);
  FeatureSchema schema = FeatureSchema::Default();
  auto binding = schema.Bind(*skeleton, "bench");
  for (auto _ : state) {
    auto features = ExtractFeatures(schema, *binding, motion, "bench");
    benchmark::DoNotOptimize(features->values.data());
  }
  state.SetItemsProcessed(state.iterations() * motion.frame_count);
}

// What opening a PoseIndex costs past reading the sections: normalising the
// rows, the bounds, the block tree (PoseIndex::Build over stored features).
void BM_PoseIndexBuild(benchmark::State& state) {
  const uint32_t motions = MotionsFor(state.range(0));
  static std::map<uint32_t, std::vector<MotionFeatures>> extracted;
  std::vector<MotionFeatures>& features = extracted[motions];
  if (features.empty()) features = Extract(motions, 1000);
  const std::vector<std::string> keys = GeneratedKeys(motions);
  uint64_t frames = 0;
  for (auto _ : state) {
    auto index = PoseIndex::Build(FeatureSchema::Default(), IndexInput(keys, features));
    frames = (*index)->frame_count();
    benchmark::DoNotOptimize(index->get());
  }
  state.counters["frames"] = static_cast<double>(frames);
  state.SetItemsProcessed(state.iterations() * frames);
}

void Sizes(benchmark::internal::Benchmark* b) {
  b->ArgNames({"k", "frames"});
  for (int64_t frames : {50000, 1000000}) {
    for (int64_t k : {1, 10}) b->Args({k, frames});
  }
}

void SmallSizes(benchmark::internal::Benchmark* b) {
  b->ArgNames({"k", "frames"});
  for (int64_t k : {1, 10}) b->Args({k, 50000});
}

// The shared CMU iClone motions (the second argument names the corpus, not a size).
void CmuIclone(benchmark::internal::Benchmark* b) {
  b->ArgNames({"k", "cmu_iclone"});
  for (int64_t k : {1, 10}) b->Args({k, kCmuIclone});
}

void LargeSizes(benchmark::internal::Benchmark* b, int64_t frames) {
  b->ArgNames({"k", "frames"});
  for (int64_t k : {1, 10}) b->Args({k, frames});
}

BENCHMARK(BM_Features)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PoseIndexBuild)->ArgName("frames")->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PoseSearch, bounds, true)->Apply(Sizes)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PoseSearch, plain_scan, false)->Apply(Sizes)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FaissFlat)->Apply(Sizes)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FaissHnsw)->Apply(SmallSizes)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Nanoflann)->Apply(Sizes)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PoseSearch, bounds, true)->Apply(CmuIclone)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PoseSearch, plain_scan, false)
    ->Apply(CmuIclone)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FaissFlat)->Apply(CmuIclone)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FaissHnsw)->Apply(CmuIclone)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Nanoflann)->Apply(CmuIclone)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PoseSearchFiltered)
    ->ArgName("pass_per_mille")
    ->Arg(10)
    ->Arg(100)
    ->Arg(1000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PoseSearchCutSegments)
    ->ArgNames({"segment_frames", "scrambled"})
    ->ArgsProduct({{2000, 100, 20, 4}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PoseSearchPhaseFilter, forward_rhand, "Dribble=ForwardD & Hand=Rhand", false)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PoseSearchPhaseFilter, forward_rhand_as_segments,
                  "Dribble=ForwardD & Hand=Rhand", true)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PoseSearchPhaseFilter, action_walk, "Action=Walk", false)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PoseSearchPhaseFilter, action_walk_as_segments, "Action=Walk", true)
    ->Unit(benchmark::kMicrosecond);

// The cases MOCAPDB_BENCH_LARGE=1 adds (see the top of the file).
void RegisterLargeCases() {
  benchmark::RegisterBenchmark("BM_PoseSearch/bounds", BM_PoseSearch, true)
      ->Apply([](benchmark::internal::Benchmark* b) { LargeSizes(b, 10000000); })
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_PoseSearch/plain_scan", BM_PoseSearch, false)
      ->Apply([](benchmark::internal::Benchmark* b) { LargeSizes(b, 10000000); })
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_FaissHnsw", BM_FaissHnsw)
      ->Apply([](benchmark::internal::Benchmark* b) { LargeSizes(b, 1000000); })
      ->Unit(benchmark::kMicrosecond);
}

}  // namespace
}  // namespace mocapdb

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  if (const char* large = std::getenv("MOCAPDB_BENCH_LARGE"); large && std::string(large) == "1") {
    mocapdb::RegisterLargeCases();
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
