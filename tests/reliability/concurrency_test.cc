// Concurrency (spec/format.md sections 7.1 and 9): one writer imports in
// batches, annotates, re-annotates, relayouts and compacts while readers read
// and verify. Readers are other processes (fork) and, in process, threads
// with their own Database objects and threads sharing one. No reader may see
// torn data: every verifying Get succeeds and equals the source motion, a
// batch of motions committed together is seen whole or not at all, a motion's
// phases are one version, never a mix. A second writer is refused with Busy.
//
// MOCAPDB_STRESS_SECONDS sets how long readers and the writer run (default 3
// for processes, 2 for threads; scripts/stress runs longer). The thread tests
// are the ones to run under ThreadSanitizer (.ci/run).
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "mocapdb/annotation_import.h"
#include "mocapdb/database.h"
#include "tests/support/reliability_support.h"

namespace mocapdb::testing {
namespace {

constexpr uint64_t kBatch = 3;  // motions put in one commit
constexpr uint32_t kVersions = 2;

uint32_t FramesOf(uint64_t id) { return 20 + static_cast<uint32_t>(id % 23); }

double Seconds(double fallback) {
  const char* text = std::getenv("MOCAPDB_STRESS_SECONDS");
  return text ? std::max(0.1, std::atof(text)) : fallback;
}

// Everything one reader checks in one committed state; an empty string when
// the state is sound, else what is wrong.
std::string VerifyState(const Database& db, uint64_t* reads) {
  const std::vector<std::string> keys = db.Keys();
  if (db.Stats().motion_count != keys.size()) return "Stats and Keys disagree";
  std::vector<uint64_t> ids;
  for (const std::string& key : keys) {
    const uint64_t id = std::stoull(key.substr(1));
    ids.push_back(id);
    auto ref = db.Find(key);
    if (!ref.ok()) return ref.status().ToString();
    auto motion = db.ReadMotion(*ref, {0, ref->frame_count()});
    if (!motion.ok()) return motion.status().ToString();
    if (!SameMotion(*motion, SourceMotion(id, FramesOf(id))))
      return key + " differs from its source";
    if (ref->layout().compression == Compression::kNone && ref->joint_count() > 1) {
      auto view = db.Rotations(*ref, 1, {0, ref->frame_count()});
      if (!view.ok()) return view.status().ToString();
      for (uint32_t f = 0; f < view->size(); ++f) {
        if (std::memcmp(&(*view)[f], &motion->rotation(f, 1), sizeof(Quat)) != 0) {
          return key + ": a view differs from Get";
        }
      }
    }
    ++*reads;
  }
  for (uint64_t id : ids) {
    for (uint64_t other = id - id % kBatch; other < id - id % kBatch + kBatch; ++other) {
      if (!std::binary_search(keys.begin(), keys.end(), KeyOf(other))) {
        return "torn batch: " + KeyOf(id) + " without " + KeyOf(other);
      }
    }
  }
  std::optional<std::vector<PhaseTuple>> phases = ReadAllPhases(db);
  if (!phases) return "the phase index does not open";
  for (uint64_t id : ids) {
    std::vector<PhaseTuple> mine;
    for (const PhaseTuple& phase : *phases) {
      if (std::get<0>(phase) == KeyOf(id)) mine.push_back(phase);
    }
    if (mine.empty()) continue;
    bool one_version = false;
    for (uint32_t version = 0; version < kVersions; ++version) {
      one_version = one_version || mine == PhaseTuples(KeyOf(id), SourcePhases(id, version));
    }
    if (!one_version) return "the phases of " + KeyOf(id) + " mix versions";
  }
  return "";
}

Status PutBatch(Database* db, uint64_t batch) {
  for (uint64_t id = batch * kBatch; id < (batch + 1) * kBatch; ++id) {
    MOCAPDB_RETURN_IF_ERROR(db->Put(KeyOf(id), SourceMotion(id, FramesOf(id)), LayoutOf(id)));
  }
  return Status::Ok();
}

// The writer's loop from batch `first_batch` on: batches of puts, their
// annotation, re-annotation and relayout of older motions, deletion of old
// batches, a compaction now and then. Returns an error message or "".
std::string WriteUntil(Database* db, const std::atomic<bool>& stop, uint64_t first_batch,
                       uint64_t* commits) {
  std::mt19937_64 random(5);
  uint64_t next_batch = first_batch, oldest_batch = 0;
  auto commit = [&](bool compact) -> std::string {
    Status status = compact ? db->Compact() : db->Commit();
    ++*commits;
    return status.ok() ? "" : status.ToString();
  };
  while (!stop.load()) {
    if (Status s = PutBatch(db, next_batch); !s.ok()) return s.ToString();
    if (std::string e = commit(false); !e.empty()) return e;
    std::vector<std::pair<std::string, Annotations>> annotations;
    for (uint64_t id = next_batch * kBatch; id < (next_batch + 1) * kBatch; ++id) {
      annotations.emplace_back(KeyOf(id), SourcePhases(id, 0));
    }
    if (next_batch > oldest_batch) {
      const uint64_t id = oldest_batch * kBatch + random() % ((next_batch - oldest_batch) * kBatch);
      annotations.emplace_back(KeyOf(id), SourcePhases(id, 1));
      if (Status s = db->Relayout(KeyOf(id), LayoutOf(id + 1 + next_batch % 7)); !s.ok()) {
        return s.ToString();
      }
    }
    if (Status s = StagePhases(db, annotations); !s.ok()) return s.ToString();
    if (std::string e = commit(false); !e.empty()) return e;
    ++next_batch;
    if (next_batch - oldest_batch > 8) {
      for (uint64_t id = oldest_batch * kBatch; id < (oldest_batch + 1) * kBatch; ++id) {
        if (Status s = db->Delete(KeyOf(id)); !s.ok()) return s.ToString();
      }
      ++oldest_batch;
      if (std::string e = commit(next_batch % 10 == 0); !e.empty()) return e;
    }
  }
  return "";
}

// Shared between the parent and its children.
constexpr int kReaders = 3;
struct SharedState {
  std::atomic<bool> stop;
  std::atomic<uint64_t> reads[kReaders];
  std::atomic<uint64_t> states[kReaders];
  std::atomic<uint64_t> commits;
  char error[kReaders + 1][512];
};

void Report(SharedState* shared, int who, const std::string& message) {
  std::snprintf(shared->error[who], sizeof(shared->error[who]), "%s", message.c_str());
}

[[noreturn]] void ReaderProcess(const std::filesystem::path& path, int reader,
                                SharedState* shared) {
  auto db = Database::Open(path.string());
  if (!db.ok()) {
    Report(shared, reader, db.status().ToString());
    _exit(1);
  }
  uint64_t reads = 0;
  while (!shared->stop.load()) {
    if (Status status = (*db)->Refresh(); !status.ok()) {
      Report(shared, reader, "Refresh: " + status.ToString());
      _exit(1);
    }
    if (std::string error = VerifyState(**db, &reads); !error.empty()) {
      Report(shared, reader,
             "generation " + std::to_string((*db)->Stats().generation) + ": " + error);
      _exit(1);
    }
    shared->reads[reader].store(reads);
    shared->states[reader].fetch_add(1);
  }
  _exit(0);
}

[[noreturn]] void WriterProcess(const std::filesystem::path& path, SharedState* shared) {
  auto db = Database::Open(path.string(), {.read_only = false});
  if (!db.ok()) {
    Report(shared, kReaders, db.status().ToString());
    _exit(1);
  }
  uint64_t commits = 0;
  const std::string error = WriteUntil(db->get(), shared->stop, 0, &commits);
  shared->commits.store(commits);
  if (!error.empty()) Report(shared, kReaders, error);
  _exit(error.empty() ? 0 : 1);
}

void CreateEmpty(const std::filesystem::path& path) {
  std::unique_ptr<Database> db = OpenWriter(path);
  ASSERT_NE(db, nullptr);
  ASSERT_TRUE(db->Commit().ok());
}

TEST(Concurrency, ReaderProcessesNeverSeeTornDataWhileAWriterWorks) {
  ScratchDir scratch;
  const std::filesystem::path path = scratch / "shared.mocapdb";
  CreateEmpty(path);
  auto* shared = static_cast<SharedState*>(mmap(
      nullptr, sizeof(SharedState), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0));
  ASSERT_NE(shared, MAP_FAILED);
  new (shared) SharedState{};
  const pid_t writer = fork();
  ASSERT_GE(writer, 0);
  if (writer == 0) WriterProcess(path, shared);
  std::vector<pid_t> readers;
  for (int r = 0; r < kReaders; ++r) {
    const pid_t reader = fork();
    ASSERT_GE(reader, 0);
    if (reader == 0) ReaderProcess(path, r, shared);
    readers.push_back(reader);
  }

  const double seconds = Seconds(3);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int busy_refusals = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    auto second = Database::Open(path.string(), {.read_only = false});
    if (!second.ok() && second.status().IsBusy()) {
      ++busy_refusals;
      EXPECT_NE(second.status().message().find(path.string()), std::string_view::npos)
          << "the refusal names the file: " << second.status().ToString();
    } else {
      ADD_FAILURE() << "a second writer was not refused with Busy: "
                    << (second.ok() ? "OK" : second.status().ToString());
    }
  }
  shared->stop.store(true);
  for (int r = 0; r <= kReaders; ++r) {
    const pid_t child = r < kReaders ? readers[r] : writer;
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
        << (r < kReaders ? "reader " + std::to_string(r) : std::string("writer")) << ": "
        << shared->error[r];
  }
  uint64_t reads = 0, states = 0;
  for (int r = 0; r < kReaders; ++r) {
    reads += shared->reads[r].load();
    states += shared->states[r].load();
  }
  std::printf(
      "%d reader processes x %.1f s against %llu commits: %llu states verified, %llu "
      "motion reads, %d second writers refused\n",
      kReaders, seconds, static_cast<unsigned long long>(shared->commits.load()),
      static_cast<unsigned long long>(states), static_cast<unsigned long long>(reads),
      busy_refusals);
  EXPECT_GT(shared->commits.load(), 10u);
  EXPECT_GT(states, static_cast<uint64_t>(kReaders));
  EXPECT_GT(busy_refusals, 0);
  munmap(shared, sizeof(SharedState));
}

TEST(Concurrency, SecondWriterInTheSameProcessGetsBusyUntilTheFirstCloses) {
  ScratchDir scratch;
  const std::filesystem::path path = scratch / "one-writer.mocapdb";
  std::unique_ptr<Database> first = OpenWriter(path);
  ASSERT_NE(first, nullptr);
  auto second = Database::Open(path.string(), {.read_only = false});
  ASSERT_FALSE(second.ok());
  EXPECT_TRUE(second.status().IsBusy()) << second.status().ToString();
  EXPECT_NE(second.status().message().find(path.string()), std::string_view::npos)
      << second.status().ToString();
  auto reader = Database::Open(path.string());
  EXPECT_TRUE(reader.ok()) << "readers take no lock: " << reader.status().ToString();
  first.reset();
  auto third = Database::Open(path.string(), {.read_only = false});
  EXPECT_TRUE(third.ok()) << third.status().ToString();
}

// Regression: Open and Refresh took the file size before reading the
// superblocks, so two commits landing in between made both slots look
// "truncated" and a healthy file failed with "no usable superblock" (found
// under ThreadSanitizer, which widens the window). Tiny commits as fast as
// possible against readers that open and refresh as fast as possible.
TEST(Concurrency, OpenAndRefreshNeverFailWhileCommitsLand) {
  ScratchDir scratch;
  const std::filesystem::path path = scratch / "race.mocapdb";
  std::unique_ptr<Database> writer_db = OpenWriter(path);
  ASSERT_NE(writer_db, nullptr);
  ASSERT_TRUE(writer_db->Commit().ok());
  std::atomic<bool> stop{false};
  std::atomic<uint64_t> commits{0};
  std::thread writer([&] {
    std::vector<std::byte> bytes(64);
    while (!stop.load()) {
      bytes[0] = static_cast<std::byte>(commits.load());
      if (!writer_db->PutSection("tick", bytes).ok() || !writer_db->Commit().ok()) return;
      commits.fetch_add(1);
    }
  });
  std::vector<std::string> errors(2);
  std::vector<uint64_t> opens(2, 0);
  std::thread opener([&] {
    while (!stop.load() && errors[0].empty()) {
      auto db = Database::Open(path.string());
      if (!db.ok()) errors[0] = db.status().ToString();
      ++opens[0];
    }
  });
  std::thread refresher([&] {
    auto db = Database::Open(path.string());
    if (!db.ok()) {
      errors[1] = db.status().ToString();
      return;
    }
    while (!stop.load() && errors[1].empty()) {
      if (Status s = (*db)->Refresh(); !s.ok()) errors[1] = s.ToString();
      ++opens[1];
    }
  });
  std::this_thread::sleep_for(std::chrono::duration<double>(Seconds(1.5)));
  stop.store(true);
  writer.join();
  opener.join();
  refresher.join();
  EXPECT_EQ(errors[0], "") << "Open after " << opens[0] << " opens";
  EXPECT_EQ(errors[1], "") << "Refresh after " << opens[1] << " refreshes";
  EXPECT_GT(commits.load(), 10u);
  std::printf("%llu commits against %llu opens and %llu refreshes\n",
              static_cast<unsigned long long>(commits.load()),
              static_cast<unsigned long long>(opens[0]), static_cast<unsigned long long>(opens[1]));
}

// In process: a writer thread on its own Database; reader threads each with
// their own Database (Refresh between passes); and threads sharing one
// Database object, which only its const methods may touch concurrently.
TEST(Concurrency, ReaderThreadsWhileAWriterThreadCommits) {
  ScratchDir scratch;
  const std::filesystem::path path = scratch / "threads.mocapdb";
  std::unique_ptr<Database> writer_db = OpenWriter(path);
  ASSERT_NE(writer_db, nullptr);
  ASSERT_TRUE(PutBatch(writer_db.get(), 0).ok());
  ASSERT_TRUE(writer_db->Commit().ok());
  // Opened before the writer goes on, never refreshed: it keeps reading the
  // first state while the writer appends, relayouts and compacts.
  auto shared_reader = Database::Open(path.string());
  ASSERT_TRUE(shared_reader.ok());
  std::atomic<bool> stop{false};
  uint64_t commits = 0;
  std::string writer_error;
  std::thread writer([&] { writer_error = WriteUntil(writer_db.get(), stop, 1, &commits); });

  constexpr int kOwn = 3, kSharing = 2;
  std::vector<std::string> errors(kOwn + kSharing);
  std::vector<uint64_t> reads(kOwn + kSharing, 0);
  std::vector<std::thread> readers;
  for (int r = 0; r < kOwn; ++r) {
    readers.emplace_back([&, r] {
      auto db = Database::Open(path.string());
      if (!db.ok()) {
        errors[r] = db.status().ToString();
        return;
      }
      while (!stop.load() && errors[r].empty()) {
        if (Status s = (*db)->Refresh(); !s.ok())
          errors[r] = s.ToString();
        else
          errors[r] = VerifyState(**db, &reads[r]);
      }
    });
  }
  for (int r = kOwn; r < kOwn + kSharing; ++r) {
    readers.emplace_back([&, r] {
      while (!stop.load() && errors[r].empty()) errors[r] = VerifyState(**shared_reader, &reads[r]);
    });
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(Seconds(2)));
  stop.store(true);
  writer.join();
  for (std::thread& reader : readers) reader.join();
  EXPECT_EQ(writer_error, "");
  for (int r = 0; r < kOwn + kSharing; ++r) EXPECT_EQ(errors[r], "") << "reader thread " << r;
  uint64_t total = 0;
  for (uint64_t n : reads) total += n;
  std::printf("%d reader threads against %llu commits: %llu motion reads\n", kOwn + kSharing,
              static_cast<unsigned long long>(commits), static_cast<unsigned long long>(total));
  EXPECT_GT(commits, 3u);
  EXPECT_GT(reads[0], 0u);
  EXPECT_GT(reads[kOwn], 0u);
}

}  // namespace
}  // namespace mocapdb::testing
