// Crashes: a child process imports (Put + Commit in batches), annotates
// (phase index sections), relayouts, deletes and compacts one database, and
// dies at a deterministic point: either at its n-th file-changing call (a
// write, fsync, truncate, rename or create: the fault injection of
// format/fault_injection.h ends it with _exit there, leveldb-style), or by
// SIGKILL at a chosen step (between two Puts, just before or after a Commit).
// No kill depends on timing, so the rounds and their kills are the same on a
// loaded machine as on an idle one. After each
// kill the parent reopens the file read-write and runs Check(): the database
// must be exactly the state after the last commit the child saw succeed, or
// the one after the commit it was in (a commit is atomic), with every motion
// bit for bit, in its layout, and every phase. The next child continues from
// there, so every round also recovers the tail a killed writer left behind.
//
// MOCAPDB_STRESS_ITERATIONS sets the number of kills (default 300; scripts/stress
// runs many more).
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "base/fault_injection.h"
#include "mocapdb/annotation_import.h"
#include "mocapdb/database.h"
#include "tests/support/reliability_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

constexpr size_t kMaxMotions = 24;

uint32_t FramesOf(uint64_t id) { return 12 + static_cast<uint32_t>(id % 17); }

enum class OpKind { kPut, kAnnotate, kRelayout, kDelete, kCompact };

struct Op {
  OpKind kind;
  uint64_t id = 0;  // the motion (its key is KeyOf(id))
  Layout layout;
  uint32_t version = 0;
};
using Transaction = std::vector<Op>;  // ended by one Commit (or the Compact it holds)

// The committed state the parent expects.
struct Model {
  std::map<uint64_t, Layout> motions;   // id -> layout
  std::map<uint64_t, uint32_t> phases;  // id -> annotation version
  uint64_t next_id = 0;

  void Apply(const Transaction& transaction) {
    for (const Op& op : transaction) {
      switch (op.kind) {
        case OpKind::kPut:
          motions[op.id] = op.layout;
          next_id = std::max(next_id, op.id + 1);
          break;
        case OpKind::kAnnotate:
          phases[op.id] = op.version;
          break;
        case OpKind::kRelayout:
          motions[op.id] = op.layout;
          break;
        case OpKind::kDelete:
          motions.erase(op.id);
          break;
        case OpKind::kCompact:
          break;
      }
    }
  }
};

// Shared with the child: how far it got.
struct Progress {
  std::atomic<uint32_t> commits;     // transactions whose Commit returned ok
  std::atomic<uint32_t> steps;       // ops and commits begun
  std::atomic<uint64_t> file_calls;  // file-changing calls made, set by a child that finished
};

// The exit status of a child ended at its fault point.
constexpr int kKilledAtFileCall = 77;

std::vector<Transaction> PlanRound(const Model& start, std::mt19937_64& random) {
  std::vector<Transaction> plan;
  Model model = start;
  for (int t = 0; t < 4; ++t) {
    Transaction transaction;
    std::vector<uint64_t> present;
    for (const auto& [id, layout] : model.motions) present.push_back(id);
    std::shuffle(present.begin(), present.end(), random);
    const uint64_t choice = random() % 10;
    const uint64_t count = 1 + random() % 3;
    if (present.empty() || (choice < 4 && present.size() < kMaxMotions)) {
      for (uint64_t n = 0; n < count; ++n) {
        const uint64_t id = model.next_id + n;
        transaction.push_back({OpKind::kPut, id, LayoutOf(id)});
      }
    } else if (choice < 6) {
      // Distinct keys: two files for one key in one import add up.
      for (uint64_t n = 0; n < count && n < present.size(); ++n) {
        const uint64_t id = present[n];
        const uint32_t version = model.phases.contains(id) ? model.phases[id] + 1 : 0;
        transaction.push_back({OpKind::kAnnotate, id, {}, version});
      }
    } else if (choice < 8) {
      const uint64_t id = present.front();
      uint64_t other = id + 1 + random() % 7;
      while (LayoutOf(other) == model.motions[id]) ++other;
      transaction.push_back({OpKind::kRelayout, id, LayoutOf(other)});
    } else if (choice < 9 || present.size() >= kMaxMotions) {
      transaction.push_back({OpKind::kDelete, present.front(), {}});
    } else {
      transaction.push_back({OpKind::kCompact, 0, {}});
    }
    model.Apply(transaction);
    plan.push_back(std::move(transaction));
  }
  return plan;
}

// The child: runs the plan, dies at step `kill_step` or at file call
// `kill_call` (never if negative).
[[noreturn]] void RunChild(const std::filesystem::path& path, const std::vector<Transaction>& plan,
                           int64_t kill_step, int64_t kill_call, Progress* progress) {
  auto step = [&] {
    if (static_cast<int64_t>(progress->steps.fetch_add(1)) == kill_step) kill(getpid(), SIGKILL);
  };
  if (kill_call >= 0) {
    ArmFileFault(FileFault::ExitWith(static_cast<uint64_t>(kill_call), kKilledAtFileCall));
  } else {
    ArmFileFault(FileFault::ExitWith(UINT64_MAX, kKilledAtFileCall));  // counts only
  }
  auto opened = Database::Open(path.string(), {.read_only = false, .create_if_missing = true});
  if (!opened.ok()) _exit(10);
  Database* db = opened->get();
  for (const Transaction& transaction : plan) {
    bool compact = false;
    std::vector<std::pair<std::string, Annotations>> annotations;
    for (const Op& op : transaction) {
      step();
      Status status;
      switch (op.kind) {
        case OpKind::kPut:
          status = db->Put(KeyOf(op.id), SourceMotion(op.id, FramesOf(op.id)), op.layout);
          break;
        case OpKind::kAnnotate:
          annotations.emplace_back(KeyOf(op.id), SourcePhases(op.id, op.version));
          break;
        case OpKind::kRelayout:
          status = db->Relayout(KeyOf(op.id), op.layout);
          break;
        case OpKind::kDelete:
          status = db->Delete(KeyOf(op.id));
          break;
        case OpKind::kCompact:
          compact = true;
          break;
      }
      if (!status.ok()) _exit(11);
    }
    if (!annotations.empty() && !StagePhases(db, annotations).ok()) _exit(12);
    step();
    if (!(compact ? db->Compact() : db->Commit()).ok()) _exit(13);
    step();  // a kill here: durable, but the parent has not been told
    progress->commits.fetch_add(1);
  }
  progress->file_calls.store(FileCallsCounted());
  _exit(0);
}

// Whether the open database holds exactly `model` (keys, layouts, phase
// versions), without reading the numbers.
bool HoldsState(const Database& db, const Model& model) {
  std::vector<std::string> keys;
  for (const auto& [id, layout] : model.motions) keys.push_back(KeyOf(id));
  std::sort(keys.begin(), keys.end());
  if (db.Keys() != keys) return false;
  for (const auto& [id, layout] : model.motions) {
    auto ref = db.Find(KeyOf(id));
    if (!ref.ok() || !(ref->layout() == layout)) return false;
  }
  std::vector<PhaseTuple> expected;
  for (const auto& [id, version] : model.phases) {
    for (const PhaseTuple& phase : PhaseTuples(KeyOf(id), SourcePhases(id, version))) {
      expected.push_back(phase);
    }
  }
  std::sort(expected.begin(), expected.end());
  std::optional<std::vector<PhaseTuple>> phases = ReadAllPhases(db);
  return phases && *phases == expected;
}

// Every motion of the model, read with verification, equals its source.
void ExpectNumbers(const Database& db, const Model& model, const std::string& context) {
  for (const auto& [id, layout] : model.motions) {
    auto ref = db.Find(KeyOf(id));
    ASSERT_TRUE(ref.ok()) << context << ": " << ref.status().ToString();
    auto motion = db.ReadMotion(*ref, {0, ref->frame_count()});
    ASSERT_TRUE(motion.ok()) << context << ": " << motion.status().ToString();
    EXPECT_TRUE(SameMotion(*motion, SourceMotion(id, FramesOf(id))))
        << context << ": " << KeyOf(id) << " differs from its source";
  }
}

// Regression: creating a database writes 8 KB of zeros, then the first
// superblock. A writer killed between the two left a file that no open could
// use, not even one asked to create it ("no usable superblock").
TEST(CrashTest, CreationKilledBeforeItsFirstSuperblockIsCreatedAgain) {
  ScratchDir scratch;
  for (size_t zeros : {size_t{0}, size_t{100}, size_t{4096}, size_t{8192}}) {
    const std::filesystem::path path = scratch / ("zeros-" + std::to_string(zeros));
    WriteFileOrDie(path, std::string(zeros, '\0'));
    auto reader = Database::Open(path.string());
    EXPECT_TRUE(reader.status().IsCorruption()) << zeros << ": " << reader.status().ToString();
    auto writer = Database::Open(path.string(), {.read_only = false});
    EXPECT_FALSE(writer.ok()) << zeros << ": opened without create_if_missing";
    auto created = Database::Open(path.string(), {.read_only = false, .create_if_missing = true});
    ASSERT_TRUE(created.ok()) << zeros << " zero bytes: " << created.status().ToString();
    ASSERT_TRUE((*created)->Put("m", SourceMotion(1, 5), LayoutOf(1)).ok());
    ASSERT_TRUE((*created)->Commit().ok());
  }
  // Anything else than zeros is not taken for an unfinished creation.
  const std::filesystem::path other = scratch / "other";
  WriteFileOrDie(other, std::string(8192, '\0') + "x");
  auto refused = Database::Open(other.string(), {.read_only = false, .create_if_missing = true});
  EXPECT_TRUE(refused.status().IsCorruption()) << refused.status().ToString();
}

int Iterations() {
  const char* text = std::getenv("MOCAPDB_STRESS_ITERATIONS");
  return text ? std::max(1, std::atoi(text)) : 300;
}

TEST(CrashTest, KilledWriterLeavesTheLastCommittedStateIntact) {
  ScratchDir scratch;
  const std::filesystem::path path = scratch / "crash.mocapdb";
  auto* progress = static_cast<Progress*>(
      mmap(nullptr, sizeof(Progress), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0));
  ASSERT_NE(progress, MAP_FAILED);
  std::mt19937_64 random(7);
  Model model;
  // The file calls of a round that ran to completion; kill points are drawn
  // a little beyond the largest seen, so that some rounds complete and the
  // bound follows the plans.
  uint64_t calls_per_round = 64;
  int kills = 0, whole_rounds = 0, in_flight_commits = 0;
  const int iterations = Iterations();
  for (int round = 0; round < iterations; ++round) {
    const std::vector<Transaction> plan = PlanRound(model, random);
    size_t steps = 0;
    for (const Transaction& transaction : plan) steps += transaction.size() + 2;
    const bool at_a_step = round % 2 == 1;
    const int64_t kill_step = at_a_step ? static_cast<int64_t>(random() % steps) : -1;
    const int64_t kill_call =
        at_a_step ? -1 : static_cast<int64_t>(random() % (calls_per_round + calls_per_round / 4));
    new (progress) Progress{};
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) RunChild(path, plan, kill_step, kill_call, progress);
    int wait_status = 0;
    ASSERT_EQ(waitpid(child, &wait_status, 0), child);
    if (WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == kKilledAtFileCall) {
      ASSERT_GE(kill_call, 0) << "round " << round;
      ++kills;
    } else if (WIFEXITED(wait_status)) {
      ASSERT_EQ(WEXITSTATUS(wait_status), 0) << "round " << round << ": the child failed";
      ++whole_rounds;
      calls_per_round = std::max<uint64_t>(calls_per_round, progress->file_calls.load());
    } else {
      ASSERT_TRUE(WIFSIGNALED(wait_status) && WTERMSIG(wait_status) == SIGKILL);
      ASSERT_TRUE(at_a_step) << "round " << round;
      ++kills;
    }

    const uint32_t commits = progress->commits.load();
    Model before = model, after = model;
    for (uint32_t t = 0; t < commits; ++t) before.Apply(plan[t]);
    after = before;
    if (commits < plan.size()) after.Apply(plan[commits]);

    const std::string context =
        "round " + std::to_string(round) + " (" + std::to_string(commits) + " commits seen)";
    auto db = Database::Open(path.string(), {.read_only = false, .create_if_missing = true});
    ASSERT_TRUE(db.ok()) << context << ": " << db.status().ToString();
    std::vector<std::string> problems;
    const Status check = (*db)->Check(&problems);
    ASSERT_TRUE(check.ok()) << context << ": " << check.ToString();
    if (HoldsState(**db, before)) {
      model = before;
    } else if (HoldsState(**db, after)) {
      model = after;
      ++in_flight_commits;
    } else {
      FAIL() << context << ": the database holds neither the state of the last commit seen nor "
             << "the next one (" << (*db)->Keys().size() << " motions)";
    }
    ExpectNumbers(**db, model, context);
    if (HasFailure()) return;
  }
  munmap(progress, sizeof(Progress));
  std::printf(
      "%d kills (%d rounds ran to completion); %d commits were durable before the "
      "child saw them return; %zu motions at the end\n",
      kills, whole_rounds, in_flight_commits, model.motions.size());
  // Deterministic for the seed (no timing is involved): most rounds died at
  // a file call or a step, some ran to completion, and the state after every
  // one of them was checked above.
  EXPECT_GT(kills, iterations / 2);
  EXPECT_GT(whole_rounds, 0);
}

}  // namespace
}  // namespace mocapdb::testing
