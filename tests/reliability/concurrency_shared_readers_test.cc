// Many readers at once: threads sharing one Database object, and reader
// processes reading one file while a writer process commits relayouts.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <thread>

#include "mocapdb/database.h"
#include "tests/support/database_test_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

TEST(Concurrency, ThreadsShareOneDatabaseForFindViewsGetsAndSkeletons) {
  TempDir dir;
  std::vector<Motion> motions;
  {
    auto writer = OpenWriter(dir / "db.mocap");
    const char* modes[] = {"full", "frame:16", "joint", "joint-frame:8"};
    for (int i = 0; i < 8; ++i) {
      motions.push_back(RandomMotion(40 + i, RandomMotionOptions{3, 10, 50, 400, 0.2}));
      ASSERT_TRUE(writer
                      ->Put(NumberedKey("m", i), motions.back(),
                            MakeLayout(modes[i % 4], i % 3 == 0 ? "zstd:1" : "none"))
                      .ok());
    }
    ASSERT_TRUE(writer->Commit().ok());
  }
  auto db = OpenReader(dir / "db.mocap");
  std::atomic<int> failures{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int round = 0; round < 60; ++round) {
        int i = (round + t) % 8;
        const Motion& expected = motions[i];
        auto ref = db->Find(NumberedKey("m", i));
        if (!ref.ok() || !db->GetSkeleton(*ref).ok()) {
          failures++;
          continue;
        }
        std::vector<Quat> rotations(expected.rotations.size());
        GetRequest request;
        request.frames = FrameRange{0, expected.frame_count};
        if (!db->Get(*ref, request, PoseBuffer{rotations, {}, {}}).ok() ||
            std::memcmp(rotations.data(), expected.rotations.data(),
                        rotations.size() * sizeof(Quat)) != 0) {
          failures++;
        }
        auto view = db->Rotations(*ref, 0, FrameRange{0, expected.frame_count});
        if (view.ok()) {
          for (uint32_t f = 0; f < view->size(); ++f) {
            if (!SameBits((*view)[f], expected.rotation(f, 0))) failures++;
          }
        } else if (!view.status().IsNotSupported()) {
          failures++;
        }
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  EXPECT_EQ(failures.load(), 0);
}

TEST(Concurrency, ReaderProcessesReadWhileAWriterProcessRelayouts) {
  TempDir dir;
  std::filesystem::path path = dir / "db.mocap";
  Motion motion = RandomMotion(77, RandomMotionOptions{12, 12, 800, 800, 0.25});
  {
    auto writer = OpenWriter(path);
    ASSERT_TRUE(writer->Put("walk", motion, MakeLayout("full")).ok());
    ASSERT_TRUE(writer->Commit().ok());
  }
  std::vector<pid_t> readers;
  for (int r = 0; r < 3; ++r) {
    pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      auto db = Database::Open(path.string());
      if (!db.ok()) _exit(3);
      std::vector<Quat> rotations(motion.rotations.size());
      for (int round = 0; round < 150; ++round) {
        if (!(*db)->Refresh().ok()) _exit(4);
        auto ref = (*db)->Find("walk");
        if (!ref.ok()) _exit(5);
        GetRequest request;
        request.frames = FrameRange{0, ref->frame_count()};
        if (!(*db)->Get(*ref, request, PoseBuffer{rotations, {}, {}}).ok()) _exit(6);
        if (std::memcmp(rotations.data(), motion.rotations.data(),
                        rotations.size() * sizeof(Quat)) != 0) {
          _exit(7);
        }
      }
      _exit(0);
    }
    readers.push_back(pid);
  }
  {
    auto writer = OpenWriter(path);
    const char* modes[] = {"joint", "frame:10", "joint-frame:32", "full"};
    for (int round = 0; round < 12; ++round) {
      ASSERT_TRUE(
          writer->Relayout("walk", MakeLayout(modes[round % 4], round % 2 ? "zstd:1" : "none"))
              .ok());
      ASSERT_TRUE(writer->Commit().ok());
    }
    ASSERT_TRUE(writer->Compact().ok());
  }
  for (pid_t pid : readers) {
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
        << "reader failed with " << (WIFEXITED(status) ? WEXITSTATUS(status) : -1);
  }
}

}  // namespace
}  // namespace mocapdb::testing
