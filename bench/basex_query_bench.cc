// PhaseQuery in the paper's semantic engine, an XML database, against the
// compiled phase index: the same ELAN documents loaded into BaseX (Debian's
// basex 9.7, its server on 127.0.0.1, started and stopped by this program) and
// into mocapdb (the work of `mocapdb annotate`), Table 1's one- and
// two-condition PhaseQueries as XQuery (bench/baselines/phase_xquery.h) and as
// PhaseQuery, in the same run.
//
// Corpora: the CMU subject 6 ELAN annotations (../shared/data), and the
// generated corpus of query_bench (prefixes of its 1,000,000 phases) at the
// scale points of $MOCAPDB_BASEX_PHASES, by default 10,000 phases (100
// motions of 100 phases), written as one .eaf per motion.
//
// Workloads (wall-clock time: BaseX works in another process):
//   BM_Load/<engine>/<corpus>           documents into the database: BaseX
//                                       db:create with time-slot resolution
//                                       and its indexes; mocapdb read every
//                                       .eaf, stage, commit
//   BM_PhaseQuery/<engine>/<corpus>/eager/<q>   every hit, serialized (BaseX)
//                                       or materialized (mocapdb)
//   BM_PhaseQuery/<engine>/<corpus>/first/<q>   the first hit: BaseX head(),
//                                       mocapdb a QueryCursor's first Next()
//   BM_RoundTrip/basex                  a prepared empty query: the floor of
//                                       one request to the server
// Engines: `basex` (times resolved at load: the fairer comparison, mocapdb's
// index resolves them at load too), `basex-slots` (cmu06 only: the documents as
// ELAN wrote them, slots looked up in the query), `mocapdb`.
//
// Before any timing, each query's BaseX result is compared with mocapdb's
// (same hits: key, segment, phases and their times); a difference prints both
// and the program exits 1. Without a BaseX server (not installed, cannot start)
// the BaseX benchmarks are skipped with the reason and mocapdb's still run.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bench/baselines/basex_server.h"
#include "bench/baselines/basex_session.h"
#include "bench/baselines/generated_phases.h"
#include "bench/baselines/harness.h"
#include "bench/baselines/phase_xquery.h"
#include "mocapdb/annotation_import.h"
#include "mocapdb/database.h"
#include "mocapdb/motion_keys.h"
#include "mocapdb/phase_query.h"

namespace {

using namespace mocapdb;         // NOLINT: a benchmark program
using namespace mocapdb::bench;  // NOLINT

bool result_mismatch = false;

// --- The BaseX server, started on first use, stopped at exit ---------------

struct BaseX {
  std::unique_ptr<BaseXServer> server;
  std::unique_ptr<BaseXSession> session;
  Status status;
};

BaseX& Server() {
  static BaseX basex = [] {
    BaseX b;
    auto server = BaseXServer::Start(std::filesystem::path(BenchDirectory()) / "basex");
    if (!server.ok()) {
      b.status = server.status();
    } else {
      b.server = std::move(*server);
      auto session = b.server->Connect();
      if (session.ok()) {
        b.session = std::move(*session);
      } else {
        b.status = session.status();
      }
    }
    if (!b.status.ok()) {
      std::fprintf(stderr, "basex_query_bench: skipping BaseX: %s\n", b.status.ToString().c_str());
    } else {
      std::fprintf(stderr, "basex_query_bench: %s on 127.0.0.1:%d\n", b.server->version().c_str(),
                   b.server->port());
    }
    return b;
  }();
  return basex;
}

// --- Corpora ----------------------------------------------------------------

struct Corpus {
  std::string name;              // "cmu06", "phases:1000000"
  std::filesystem::path folder;  // its .eaf files
  bool exists = false;
  size_t documents = 0, phases = 0, bytes = 0;
  std::unique_ptr<Database> db;  // mocapdb, read-only, after LoadMocapdb
  PhaseIndex index;
  bool basex_loaded = false, basex_slots_loaded = false;
  Status basex_status;
};

std::string DatabaseName(const Corpus& corpus, bool slots) {
  std::string name = corpus.name;
  std::replace(name.begin(), name.end(), ':', '_');
  return slots ? name + "_slots" : name;
}

void CountFiles(Corpus* corpus) {
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(corpus->folder, error)) {
    if (entry.path().extension() != ".eaf") continue;
    ++corpus->documents;
    corpus->bytes += entry.file_size();
  }
  corpus->exists = corpus->documents > 0;
}

Corpus& GetCorpus(const std::string& name) {
  static std::map<std::string, Corpus> corpora;
  auto [it, added] = corpora.try_emplace(name);
  Corpus& corpus = it->second;
  if (!added) return corpus;
  corpus.name = name;
  if (name == "cmu06") {
    corpus.folder = SharedDataDir() / "annotations/cmu06/eaf";
    CountFiles(&corpus);
    return corpus;
  }
  const int motions = std::stoi(name.substr(name.find(':') + 1)) / kGeneratedPhasesPerMotion;
  corpus.folder = std::filesystem::path(BenchDirectory()) / ("eaf-" + std::to_string(motions));
  std::filesystem::create_directories(corpus.folder);
  for (const GeneratedMotion& motion : GeneratePhaseCorpus(motions)) {
    if (Status status = WriteGeneratedElan(motion, corpus.folder / (motion.key + ".eaf"));
        !status.ok()) {
      std::fprintf(stderr, "basex_query_bench: %s\n", status.ToString().c_str());
      return corpus;
    }
  }
  CountFiles(&corpus);
  return corpus;
}

// What `mocapdb annotate DB FILES...` does, into a new database file.
Status LoadMocapdb(Corpus* corpus) {
  corpus->db.reset();
  const std::string path =
      (std::filesystem::path(BenchDirectory()) / (DatabaseName(*corpus, false) + ".mocap"))
          .string();
  std::error_code error;
  std::filesystem::remove(path, error);
  std::vector<std::pair<std::string, Annotations>> motions;
  for (const auto& entry : std::filesystem::directory_iterator(corpus->folder)) {
    if (entry.path().extension() != ".eaf") continue;
    auto annotations = ReadAnnotationFile(entry.path());
    if (!annotations.ok()) return annotations.status();
    motions.emplace_back(MotionKeyFor(entry.path(), {}, {}), std::move(*annotations));
  }
  {
    auto writer = Database::Open(path, {.read_only = false, .create_if_missing = true});
    if (!writer.ok()) return writer.status();
    if (Status status = StagePhases(writer->get(), motions); !status.ok()) return status;
    if (Status status = (*writer)->Commit(); !status.ok()) return status;
  }
  auto reader = Database::Open(path);
  if (!reader.ok()) return reader.status();
  auto index = PhaseIndex::Open(**reader);
  if (!index.ok()) return index.status();
  corpus->db = std::move(*reader);
  corpus->index = *index;
  corpus->phases = corpus->index.interval_count();
  return Status::Ok();
}

// Checks that INFO DB reports the text, attribute and token indexes built and
// up to date. REQUIRES: `database` is the session's open database.
Status CheckIndexes(BaseXSession& session, const std::string& database) {
  auto info = session.Command("INFO DB");
  if (!info.ok()) return info.status();
  for (const char* line :
       {"TEXTINDEX: true", "ATTRINDEX: true", "TOKENINDEX: true", "UPTODATE: true"}) {
    if (info->find(line) == std::string::npos) {
      return Status::Corruption("BaseX database " + database + ": INFO DB lacks '" + line + "':\n" +
                                *info);
    }
  }
  return Status::Ok();
}

// The documents into BaseX (indexes built as the database is created).
Status LoadBaseX(Corpus* corpus, SlotTimes times) {
  BaseX& basex = Server();
  if (!basex.status.ok()) return basex.status;
  const std::string database = DatabaseName(*corpus, times == SlotTimes::kResolvedInQuery);
  auto created =
      basex.session->Command("XQUERY " + CreateDatabaseXQuery(database, corpus->folder, times));
  if (!created.ok()) return created.status();
  if (auto opened = basex.session->Command("OPEN " + database); !opened.ok()) {
    return opened.status();
  }
  Status checked = CheckIndexes(*basex.session, database);
  auto closed = basex.session->Command("CLOSE");
  if (!checked.ok()) return checked;
  if (!closed.ok()) return closed.status();
  (times == SlotTimes::kPrecomputed ? corpus->basex_loaded : corpus->basex_slots_loaded) = true;
  return Status::Ok();
}

// The corpus loaded where `engine` needs it (untimed when no BM_Load ran).
Status EnsureLoaded(Corpus* corpus, const std::string& engine) {
  if (!corpus->exists) return Status::NotFound(corpus->folder.string() + ": no .eaf files");
  if (!corpus->db) {
    if (Status status = LoadMocapdb(corpus); !status.ok()) return status;
  }
  if (engine == "basex" && !corpus->basex_loaded) return LoadBaseX(corpus, SlotTimes::kPrecomputed);
  if (engine == "basex-slots" && !corpus->basex_slots_loaded) {
    return LoadBaseX(corpus, SlotTimes::kResolvedInQuery);
  }
  return Status::Ok();
}

void BM_Load(benchmark::State& state, const std::string& engine, const std::string& name) {
  Corpus& corpus = GetCorpus(name);
  if (!corpus.exists) return state.SkipWithError((corpus.folder.string() + " is absent").c_str());
  auto load = [&] {
    return engine == "mocapdb" ? LoadMocapdb(&corpus)
           : engine == "basex" ? LoadBaseX(&corpus, SlotTimes::kPrecomputed)
                               : LoadBaseX(&corpus, SlotTimes::kResolvedInQuery);
  };
  // One untimed load first: the JVM compiles BaseX's parser and index builder
  // on it (and the page cache holds the files for both engines).
  if (Status status = load(); !status.ok()) return state.SkipWithError(status.ToString().c_str());
  for (auto _ : state) {
    if (Status status = load(); !status.ok()) {
      return state.SkipWithError(status.ToString().c_str());
    }
  }
  state.counters["documents"] = static_cast<double>(corpus.documents);
  state.counters["phases"] = static_cast<double>(corpus.phases);
  state.counters["input_bytes"] = static_cast<double>(corpus.bytes);
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * corpus.bytes));
}

// --- Queries ----------------------------------------------------------------

struct Query {
  std::vector<PhaseCondition> conditions;
  std::string Text() const {
    std::string text;
    for (const PhaseCondition& c : conditions) {
      text += (text.empty() ? "" : " & ") + c.channel + "=" + c.value;
    }
    return text;
  }
};

const std::vector<Query>& Table1() {
  static const std::vector<Query> queries = [] {
    std::vector<Query> q;
    for (const char* dribble : {"ForwardD", "BackwardD", "StillD"}) {
      q.push_back({{{"Dribble", dribble}}});
      q.push_back({{{"Dribble", dribble}, {"Hand", "Rhand"}}});
      q.push_back({{{"Dribble", dribble}, {"Hand", "Lhand"}}});
    }
    return q;
  }();
  return queries;
}

const std::vector<Query>& GeneratedQueries() {
  static const std::vector<Query> queries = {
      {{{"Action", "Shoot"}}},                      // rare: ~1,500 hits at 1M phases
      {{{"Action", "Shoot"}, {"Hand", "Lhand"}}},   // query_bench's target, ~1,400 hits
      {{{"Dribble", "StillD"}, {"Hand", "Lhand"}}}  // both frequent: ~27,000 hits
  };
  return queries;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  size_t at = 0;
  while (at < text.size()) {
    size_t end = text.find('\n', at);
    if (end == std::string::npos) end = text.size();
    lines.push_back(text.substr(at, end - at));
    at = end + 1;
  }
  return lines;
}

// "Executes" a prepared BaseX query a few times so the JVM has compiled the
// paths it takes before the timing starts.
constexpr int kBaseXWarmUps = 3;

// mocapdb's hits of `query` as lines, in mocapdb's order.
Result<std::vector<std::string>> MocapdbLines(const Corpus& corpus, const PhaseQuery& query) {
  auto hits = Evaluate(corpus.index, query);
  if (!hits.ok()) return hits.status();
  std::vector<std::string> lines;
  for (const QueryHit& hit : *hits) lines.push_back(HitLine(hit));
  return lines;
}

// Compares BaseX's eager and first results of `query` with mocapdb's, once per
// corpus, engine and query. Hits are compared as sorted lists (BaseX returns
// document order: key order, then each annotation's order in its tier, not
// mocapdb's documented order); the first hit must be the first of BaseX's own
// full result and one of mocapdb's hits.
Status CheckAgainstMocapdb(const Corpus& corpus, const std::string& engine, const Query& query,
                           const PhaseQuery& parsed) {
  static std::map<std::string, Status> checked;
  const std::string id = corpus.name + "/" + engine + "/" + query.Text();
  if (auto it = checked.find(id); it != checked.end()) return it->second;
  Status& verdict = checked[id];
  auto expected = MocapdbLines(corpus, parsed);
  if (!expected.ok()) return verdict = expected.status();
  const std::string database = DatabaseName(corpus, engine == "basex-slots");
  const SlotTimes times =
      engine == "basex-slots" ? SlotTimes::kResolvedInQuery : SlotTimes::kPrecomputed;
  BaseXSession& session = *Server().session;
  auto all = session.Command("XQUERY " + PhaseXQuery(database, query.conditions, times, false));
  if (!all.ok()) return verdict = all.status();
  auto first = session.Command("XQUERY " + PhaseXQuery(database, query.conditions, times, true));
  if (!first.ok()) return verdict = first.status();
  std::vector<std::string> got = Lines(*all), want = *expected;
  std::sort(got.begin(), got.end());
  std::sort(want.begin(), want.end());
  const std::vector<std::string> basex_order = Lines(*all);
  std::string problem;
  if (got != want) {
    auto [g, w] = std::mismatch(got.begin(), got.end(), want.begin(), want.end());
    problem = std::to_string(got.size()) + " BaseX hits, " + std::to_string(want.size()) +
              " mocapdb hits; first difference: BaseX '" + (g == got.end() ? "(none)" : *g) +
              "', mocapdb '" + (w == want.end() ? "(none)" : *w) + "'";
  } else if (basex_order.empty() ? !first->empty() : *first != basex_order.front()) {
    problem = "BaseX's first hit '" + *first + "' is not the first of its full result";
  }
  if (!problem.empty()) {
    std::fprintf(stderr, "basex_query_bench: RESULT MISMATCH %s %s on %s: %s\n", engine.c_str(),
                 query.Text().c_str(), corpus.name.c_str(), problem.c_str());
    result_mismatch = true;
    return verdict = Status::Corruption("BaseX and mocapdb disagree: " + problem);
  }
  return verdict = Status::Ok();
}

void BM_PhaseQuery(benchmark::State& state, const std::string& engine, const std::string& name,
                   const Query& query, bool first_only) {
  Corpus& corpus = GetCorpus(name);
  state.SetLabel(query.Text());
  if (Status status = EnsureLoaded(&corpus, engine); !status.ok()) {
    return state.SkipWithError(status.ToString().c_str());
  }
  auto parsed = PhaseQuery::Parse(query.Text(), corpus.index);
  if (!parsed.ok()) return state.SkipWithError(parsed.status().ToString().c_str());
  if (engine == "mocapdb") {
    size_t hits = 0;
    QueryHit hit;
    for (auto _ : state) {
      if (first_only) {
        auto cursor = QueryCursor::Open(corpus.index, *parsed);
        hits = cursor->Next(&hit) ? 1 : 0;
        benchmark::DoNotOptimize(hit.start_ms);
      } else {
        auto result = Evaluate(corpus.index, *parsed);
        hits = result->size();
        benchmark::DoNotOptimize(result->data());
      }
    }
    state.counters["hits"] = static_cast<double>(hits);
    return;
  }
  if (Status status = CheckAgainstMocapdb(corpus, engine, query, *parsed); !status.ok()) {
    return state.SkipWithError(status.ToString().c_str());
  }
  BaseXSession& session = *Server().session;
  const SlotTimes times =
      engine == "basex-slots" ? SlotTimes::kResolvedInQuery : SlotTimes::kPrecomputed;
  auto id = session.Prepare(PhaseXQuery(DatabaseName(corpus, engine == "basex-slots"),
                                        query.conditions, times, first_only));
  if (!id.ok()) return state.SkipWithError(id.status().ToString().c_str());
  std::string result;
  for (int i = 0; i < kBaseXWarmUps; ++i) {
    if (Status status = session.Execute(*id, &result); !status.ok()) {
      return state.SkipWithError(status.ToString().c_str());
    }
  }
  for (auto _ : state) {
    if (Status status = session.Execute(*id, &result); !status.ok()) {
      return state.SkipWithError(status.ToString().c_str());
    }
    benchmark::DoNotOptimize(result.data());
  }
  state.counters["hits"] =
      static_cast<double>(std::count(result.begin(), result.end(), '\n') + !result.empty());
  state.counters["result_bytes"] = static_cast<double>(result.size());
  session.CloseQuery(*id);
}

void BM_RoundTrip(benchmark::State& state) {
  BaseX& basex = Server();
  if (!basex.status.ok()) return state.SkipWithError(basex.status.ToString().c_str());
  auto id = basex.session->Prepare("()");
  if (!id.ok()) return state.SkipWithError(id.status().ToString().c_str());
  std::string result;
  for (auto _ : state) {
    if (Status status = basex.session->Execute(*id, &result); !status.ok()) {
      return state.SkipWithError(status.ToString().c_str());
    }
  }
  basex.session->CloseQuery(*id);
}

// The generated corpus sizes, in phases: $MOCAPDB_BASEX_PHASES (a comma-separated
// list, e.g. 10000,100000,1000000), by default 10,000 only: on this project's
// loaded 2-core machine BaseX took 21 s to load 10,000 phases and 315 s for
// 100,000 (with the stored-update resolution since replaced), so larger points
// do not fit a benchmark run of a few minutes.
std::vector<int> GeneratedScalePoints() {
  const char* env = std::getenv("MOCAPDB_BASEX_PHASES");
  std::vector<int> points;
  std::string list = env ? env : "10000";
  for (size_t at = 0; at < list.size();) {
    size_t comma = list.find(',', at);
    if (comma == std::string::npos) comma = list.size();
    const int phases = std::atoi(list.substr(at, comma - at).c_str());
    if (phases >= kGeneratedPhasesPerMotion) points.push_back(phases);
    at = comma + 1;
  }
  return points;
}

// The least of a few repetitions: the machine's two cores are shared.
benchmark::internal::Benchmark* LeastOf(benchmark::internal::Benchmark* b, int repetitions) {
  return b->UseRealTime()
      ->Repetitions(repetitions)
      ->ReportAggregatesOnly(true)
      ->ComputeStatistics("min", [](const std::vector<double>& values) {
        return *std::min_element(values.begin(), values.end());
      });
}

void RegisterCorpus(const std::string& corpus, const std::vector<Query>& queries,
                    const std::vector<std::string>& engines, bool large) {
  for (const std::string& engine : engines) {
    benchmark::RegisterBenchmark(("BM_Load/" + engine + "/" + corpus).c_str(), BM_Load, engine,
                                 corpus)
        ->UseRealTime()
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond);
  }
  for (const std::string& engine : engines) {
    for (bool first : {false, true}) {
      for (size_t q = 0; q < queries.size(); ++q) {
        const std::string name = "BM_PhaseQuery/" + engine + "/" + corpus + "/" +
                                 (first ? "first/" : "eager/") + std::to_string(q);
        auto* b = benchmark::RegisterBenchmark(name.c_str(), BM_PhaseQuery, engine, corpus,
                                               queries[q], first);
        // A large corpus's BaseX queries take seconds: one timed execution each.
        if (large && engine != "mocapdb" && !first) {
          b->UseRealTime()->Iterations(1)->Unit(benchmark::kMillisecond);
        } else {
          LeastOf(b, 3)->Unit(benchmark::kMicrosecond);
        }
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  LeastOf(benchmark::RegisterBenchmark("BM_RoundTrip/basex", BM_RoundTrip), 3)
      ->Unit(benchmark::kMicrosecond);
  RegisterCorpus("cmu06", Table1(), {"mocapdb", "basex", "basex-slots"}, false);
  for (int phases : GeneratedScalePoints()) {
    RegisterCorpus("phases:" + std::to_string(phases), GeneratedQueries(), {"mocapdb", "basex"},
                   phases >= 100000);
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (result_mismatch) {
    std::fprintf(stderr,
                 "basex_query_bench: FAILED: BaseX and mocapdb returned different hits "
                 "(RESULT MISMATCH above)\n");
    return 1;
  }
  return 0;
}
