// kill -9 of a writer at a random moment of an import or a relayout leaves the
// database at a committed state: it opens, Check passes, and every motion it
// holds has exactly the numbers that were put (spec/format.md section 7.2).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <random>
#include <thread>

#include "mocapdb/database.h"
#include "tests/support/database_test_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

// The motion every key "k<i>" must hold, whatever its layout.
Motion MotionFor(uint64_t i) {
  return RandomMotion(9000 + i, RandomMotionOptions{3, 8, 20, 400, 0.3});
}

// The child: puts motions k0, k1, ... in small batches, relayouts them, deletes
// some and puts them back, forever. Never returns.
[[noreturn]] void WriteForever(const std::filesystem::path& path, uint64_t start) {
  OpenOptions options;
  options.read_only = false;
  options.create_if_missing = true;
  auto db = Database::Open(path.string(), options);
  if (!db.ok()) _exit(3);
  const char* modes[] = {"full", "frame:10", "joint", "joint-frame:16"};
  for (uint64_t i = start;; ++i) {
    Layout layout = MakeLayout(modes[i % 4], i % 3 == 0 ? "zstd:1" : "none");
    if (!(*db)->Put(NumberedKey("k", i % 40), MotionFor(i % 40), layout, true).ok()) _exit(4);
    if (i % 3 == 0 && !(*db)->Commit().ok()) _exit(5);
    if (i % 7 == 0 && (*db)->Commit().ok() && (*db)->Find(NumberedKey("k", (i / 7) % 40)).ok()) {
      if (!(*db)->Relayout(NumberedKey("k", (i / 7) % 40), MakeLayout(modes[(i / 7) % 4])).ok()) {
        _exit(6);
      }
      if (!(*db)->Commit().ok()) _exit(7);
    }
  }
}

void ExpectCommittedState(const std::filesystem::path& path, int round, size_t* keys_seen) {
  auto reader = Database::Open(path.string());
  if (!reader.ok() && (reader.status().IsNotFound() ||
                       (reader.status().IsCorruption() &&
                        reader.status().message().find("empty") != std::string_view::npos))) {
    return;  // killed before the file was created or initialized
  }
  ASSERT_TRUE(reader.ok()) << "round " << round << ": " << reader.status().ToString();
  std::vector<std::string> problems;
  Status check = (*reader)->Check(&problems);
  ASSERT_TRUE(check.ok()) << "round " << round << ": " << check.ToString();
  *keys_seen = (*reader)->Keys().size();
  for (const std::string& key : (*reader)->Keys()) {
    auto ref = (*reader)->Find(key);
    ASSERT_TRUE(ref.ok());
    auto motion = (*reader)->ReadMotion(*ref, FrameRange{0, ref->frame_count()});
    ASSERT_TRUE(motion.ok()) << motion.status().ToString();
    Motion expected = MotionFor(std::stoull(key.substr(1)));
    ExpectSameFrames(expected, FrameRange{0, expected.frame_count}, *motion);
  }
  // A writer can take over: it cuts the uncommitted tail and commits on top.
  auto writer = OpenWriter(path);
  ASSERT_NE(writer, nullptr);
  ASSERT_TRUE(writer->Put("after", MotionFor(1), MakeLayout("full"), true).ok());
  ASSERT_TRUE(writer->Commit().ok());
  ASSERT_TRUE(writer->Delete("after").ok());
  ASSERT_TRUE(writer->Commit().ok());
  EXPECT_TRUE(writer->Check().ok());
}

TEST(CrashTest, KillMinusNineDuringImportAndRelayoutLeavesACommittedState) {
  TempDir dir;
  std::filesystem::path path = dir / "db.mocap";
  std::mt19937_64 rng(2024);
  int killed_mid_write = 0;
  size_t most_keys = 0;
  for (int round = 0; round < 30; ++round) {
    pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) WriteForever(path, static_cast<uint64_t>(round) * 13);
    std::this_thread::sleep_for(std::chrono::microseconds(2000 + rng() % 60000));
    kill(child, SIGKILL);
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status))
        << "the writer stopped by itself: exit " << WEXITSTATUS(status);
    killed_mid_write++;
    size_t keys = 0;
    ExpectCommittedState(path, round, &keys);
    most_keys = std::max(most_keys, keys);
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_EQ(killed_mid_write, 30);
  // At least one commit must have landed for the kills to test anything; how
  // many depends on the machine's speed (8 under ThreadSanitizer here).
  EXPECT_GT(most_keys, 0u) << "no writer got far enough to commit";
}

}  // namespace
}  // namespace mocapdb::testing
