// Reading a database by URL (spec/remote.md): the requests, bytes and round
// trips of each operation and its time, from nginx on loopback behind the
// tests' proxy adding 0 or 20 ms per request (tests/remote/), on files of
// 100, 10,000 and 100,000 motions (8 joints, 8 frames each) and on a
// generated, annotated corpus of 100 motions for PhaseQuery and match.
//
// Every operation is cold: a fresh Database opened on the URL (untimed)
// before each one, so that nothing it reads is cached. Counters are per
// operation: requests, kilobytes received, round trips (batches waited on).
// Real time is the measure (the operation waits on the network); the CPU
// time beside it is the client's own work.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "bench/baselines/harness.h"
#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/database.h"
#include "mocapdb/phase_index.h"
#include "mocapdb/phase_query.h"
#include "mocapdb/pose_index.h"
#include "tests/remote/http_fixture_support.h"

namespace mocapdb::bench {
namespace {

namespace fs = std::filesystem;
using testing::FaultProxy;
using testing::NginxServer;

constexpr uint32_t kMotionCounts[] = {100, 10'000, 100'000};
constexpr uint32_t kFrames = 8;
constexpr uint32_t kJoints = 8;
constexpr int kDelays[] = {0, 20};
// Fixed: each operation's untimed open costs more than a warm operation, so
// letting the library pick the count from the timed part would run for hours.
constexpr int kIterations = 30;

fs::path ServedDirectory() { return fs::path(BenchDirectory()) / "remote"; }

std::string ScaleFile(uint32_t motions) { return Numbered("scale_", motions) + ".mocapdb"; }

void MakeScaleDatabase(uint32_t motions) {
  const fs::path path = ServedDirectory() / ScaleFile(motions);
  if (fs::exists(path)) return;
  OpenOptions options;
  options.read_only = false;
  options.create_if_missing = true;
  auto db = Database::Open(path.string(), options);
  if (!db.ok()) std::abort();
  auto skeleton = synth::SkeletonWithJoints(kJoints);
  for (uint32_t i = 0; i < motions; ++i) {
    if (!(*db)
             ->Put(Numbered("s", i), synth::GenerateMotion(skeleton, kFrames, 700000 + i), Layout{})
             .ok()) {
      std::abort();
    }
    if ((i + 1) % 5000 == 0 && !(*db)->Commit().ok()) std::abort();
  }
  if (!(*db)->Commit().ok()) std::abort();
}

// The command beside this program (build/bench/ -> build/cli/mocapdb).
std::string CommandPath() {
  if (const char* bin = std::getenv("MOCAPDB_BIN")) return bin;
  return (fs::read_symlink("/proc/self/exe").parent_path() / "../cli/mocapdb").string();
}

void MakeAnnotatedDatabase() {
  const fs::path db = ServedDirectory() / "annotated.mocapdb";
  if (fs::exists(db)) return;
  const fs::path corpus = ServedDirectory() / "annotated_corpus";
  const std::string bin = CommandPath();
  const std::string make = bin + " generate " + corpus.string() +
                           " --motions 100 --frames 240 --seed 11 > /dev/null && " + bin +
                           " import " + db.string() + " " + corpus.string() + " > /dev/null && " +
                           bin + " annotate " + db.string() + " " + corpus.string() +
                           "/*.eaf > /dev/null";
  if (std::system(make.c_str()) != 0) std::abort();
}

// nginx over the served directory and one proxy per added delay, for the program's life.
struct Hosts {
  std::unique_ptr<NginxServer> nginx;
  std::unique_ptr<FaultProxy> proxies[2];
};

// A function-local static: destroyed at exit, which stops nginx.
Hosts& GetHosts() {
  static Hosts hosts = [] {
    fs::create_directories(ServedDirectory());
    for (uint32_t motions : kMotionCounts) MakeScaleDatabase(motions);
    MakeAnnotatedDatabase();
    Hosts made;
    made.nginx = std::make_unique<NginxServer>(ServedDirectory(),
                                               fs::path(BenchDirectory()) / "remote_nginx");
    if (!made.nginx->running()) std::abort();
    for (int i = 0; i < 2; ++i) {
      made.proxies[i] = std::make_unique<FaultProxy>(made.nginx->port(), kDelays[i]);
    }
    return made;
  }();
  return hosts;
}

std::string UrlOf(int delay_index, const std::string& file) {
  return GetHosts().proxies[delay_index]->UrlOf(file);
}

std::unique_ptr<Database> OpenOrAbort(const std::string& url) {
  auto db = Database::Open(url);
  if (!db.ok()) std::abort();
  return std::move(*db);
}

// Adds the requests, bytes and round trips from `before` to `after` to the totals.
struct Totals {
  double requests = 0;
  double bytes = 0;
  double round_trips = 0;
  void Add(const RemoteReadStats& before, const RemoteReadStats& after) {
    requests += static_cast<double>(after.requests - before.requests);
    bytes += static_cast<double>(after.bytes - before.bytes);
    round_trips += static_cast<double>(after.round_trips - before.round_trips);
  }
  void Report(benchmark::State& state) const {
    const double n = static_cast<double>(state.iterations());
    state.counters["requests"] = requests / n;
    state.counters["KiB"] = bytes / n / 1024;
    state.counters["round_trips"] = round_trips / n;
  }
};

enum class Operation { kOpen, kFind, kGetOneJoint, kGetMotion };

void BM_Remote(benchmark::State& state, Operation operation, uint32_t motions, int delay_index) {
  const std::string url = UrlOf(delay_index, ScaleFile(motions));
  ProbeRandom random(motions);
  Totals totals;
  for (auto _ : state) {
    std::unique_ptr<Database> db;
    if (operation != Operation::kOpen) {
      state.PauseTiming();
      db = OpenOrAbort(url);
      state.ResumeTiming();
    }
    const RemoteReadStats before = db ? db->RemoteStats() : RemoteReadStats{};
    if (operation == Operation::kOpen) db = OpenOrAbort(url);
    if (operation != Operation::kOpen) {
      auto ref = db->Find(Numbered("s", random.Below(motions)));
      if (!ref.ok()) std::abort();
      if (operation == Operation::kGetOneJoint) {
        auto view = db->Rotations(*ref, 3, FrameRange{0, ref->frame_count()});
        if (!view.ok()) std::abort();
        std::vector<Quat> copy(ref->frame_count());
        for (uint32_t f = 0; f < ref->frame_count(); ++f) copy[f] = (*view)[f];
        benchmark::DoNotOptimize(copy.data());
      } else if (operation == Operation::kGetMotion) {
        auto motion = db->ReadMotion(*ref, FrameRange{0, ref->frame_count()});
        if (!motion.ok()) std::abort();
        benchmark::DoNotOptimize(motion->rotations.data());
      }
    }
    totals.Add(before, db->RemoteStats());
    state.PauseTiming();
    db.reset();
    state.ResumeTiming();
  }
  totals.Report(state);
}

void BM_RemotePhaseQuery(benchmark::State& state, int delay_index) {
  const std::string url = UrlOf(delay_index, "annotated.mocapdb");
  Totals totals;
  for (auto _ : state) {
    state.PauseTiming();
    auto db = OpenOrAbort(url);
    state.ResumeTiming();
    const RemoteReadStats before = db->RemoteStats();
    auto index = PhaseIndex::Open(*db);
    if (!index.ok()) std::abort();
    auto query = PhaseQuery::Parse("Dribble=ForwardD & Hand=Rhand", *index);
    if (!query.ok()) std::abort();
    auto hits = Evaluate(*index, *query);
    if (!hits.ok()) std::abort();
    benchmark::DoNotOptimize(hits->data());
    totals.Add(before, db->RemoteStats());
  }
  totals.Report(state);
}

void BM_RemoteMatch(benchmark::State& state, int delay_index) {
  const std::string url = UrlOf(delay_index, "annotated.mocapdb");
  Totals totals;
  for (auto _ : state) {
    state.PauseTiming();
    auto db = OpenOrAbort(url);
    state.ResumeTiming();
    const RemoteReadStats before = db->RemoteStats();
    auto poses = PoseIndex::Open(*db);
    if (!poses.ok()) std::abort();
    auto features = (*poses)->StoredFeatures("synth_0042", 100);
    if (!features.ok()) std::abort();
    auto result = (*poses)->Search(*features, PoseSearchOptions{});
    if (!result.ok()) std::abort();
    benchmark::DoNotOptimize(result->matches.data());
    totals.Add(before, db->RemoteStats());
  }
  totals.Report(state);
}

void Register() {
  const std::pair<Operation, const char*> operations[] = {
      {Operation::kOpen, "open"},
      {Operation::kFind, "find"},
      {Operation::kGetOneJoint, "get_one_joint"},
      {Operation::kGetMotion, "get_motion"}};
  for (int d = 0; d < 2; ++d) {
    const std::string delay = "/delay_ms:" + std::to_string(kDelays[d]);
    for (const auto& [operation, name] : operations) {
      for (uint32_t motions : kMotionCounts) {
        benchmark::RegisterBenchmark(
            ("remote/" + std::string(name) + "/motions:" + std::to_string(motions) + delay).c_str(),
            BM_Remote, operation, motions, d)
            ->Iterations(kIterations)
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);
      }
    }
    benchmark::RegisterBenchmark(("remote/phase_query/motions:100" + delay).c_str(),
                                 BM_RemotePhaseQuery, d)
        ->Iterations(kIterations)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("remote/match/motions:100" + delay).c_str(), BM_RemoteMatch, d)
        ->Iterations(kIterations)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
  }
}

}  // namespace
}  // namespace mocapdb::bench

int main(int argc, char** argv) {
  mocapdb::bench::Register();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
