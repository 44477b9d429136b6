// Readers that live for hours (issue 14): a reader that refreshes every frame
// while a writer commits and compacts holds only the snapshots someone uses,
// so its mappings and resident set stay bounded; a view pins the state it was
// taken from and stays correct while held; its mapping goes when it does.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "mocapdb/database.h"
#include "tests/support/database_test_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

// The resident set (VmRSS) and its part that is mapped file pages (RssFile +
// RssShmem: a database on tmpfs is shared memory), from /proc/self/status.
struct Resident {
  uint64_t total = 0;
  uint64_t files = 0;
};

Resident ResidentNow() {
  std::ifstream status("/proc/self/status");
  Resident resident;
  std::string field;
  uint64_t kib = 0;
  while (status >> field) {
    if (field == "VmRSS:" && status >> kib) resident.total = kib << 10;
    if ((field == "RssFile:" || field == "RssShmem:") && status >> kib) resident.files += kib << 10;
  }
  return resident;
}

// AddressSanitizer keeps freed heap in quarantine (256 MB by default), so the
// whole resident set says nothing there; the file pages still do.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kHeapIsQuarantined = true;
#else
constexpr bool kHeapIsQuarantined = false;
#endif

uint64_t InodeOf(const std::filesystem::path& path) {
  struct stat info {};
  return ::stat(path.c_str(), &info) == 0 ? info.st_ino : 0;
}

constexpr int kBaseMotions = 6;
constexpr int kCommits = 200;
constexpr int kCompactEvery = 10;  // 20 compactions: 20 files the reader moves through
constexpr int kRefreshes = 100000;

// The writer process: kCommits commits of one small motion each; after every
// kCompactEvery-th it compacts (a new file, renamed over the path), says so
// on `done` and waits for the reader's word on `ack`, so that the reader sees
// every compacted file whatever the machine's speed. Exits 0 when all went well.
[[noreturn]] void RunCompactingWriter(const std::filesystem::path& path, int done, int ack) {
  auto writer = Database::Open(path.string(), OpenOptions{.read_only = false});
  if (!writer.ok()) _exit(3);
  const Motion tick = RandomMotion(5, RandomMotionOptions{2, 2, 4, 4, 0.0});
  for (int commit = 1; commit <= kCommits; ++commit) {
    if (!(*writer)->Put(NumberedKey("tick/", commit), tick, MakeLayout("full")).ok()) _exit(4);
    if (!(*writer)->Commit().ok()) _exit(5);
    if (commit % kCompactEvery != 0) continue;
    if (!(*writer)->Compact().ok()) _exit(6);
    char token = 'c';
    if (::write(done, &token, 1) != 1 || ::read(ack, &token, 1) != 1) _exit(7);
  }
  _exit(0);
}

TEST(Concurrency, RefreshingReaderKeepsItsMappingsAndResidentSetBounded) {
  TempDir dir;
  const std::filesystem::path path = dir / "db.mocap";
  std::vector<Motion> motions;
  {
    auto writer = OpenWriter(path);
    for (int i = 0; i < kBaseMotions; ++i) {
      motions.push_back(RandomMotion(100 + i, RandomMotionOptions{38, 38, 500, 500, 0.0}));
      ASSERT_TRUE(writer->Put(NumberedKey("base/", i), motions.back(), MakeLayout("full")).ok());
    }
    ASSERT_TRUE(writer->Commit().ok());
  }
  const uint64_t first_inode = InodeOf(path);
  auto reader = OpenReader(path);
  // Reads every base motion (verified): the whole file's data is touched and
  // counts in the resident set while its mapping lives.
  auto read_everything = [&] {
    for (int i = 0; i < kBaseMotions; ++i) {
      auto ref = reader->Find(NumberedKey("base/", i));
      ASSERT_TRUE(ref.ok()) << ref.status().ToString();
      std::vector<Quat> rotations(motions[i].rotations.size());
      std::vector<Vec3> translations(motions[i].translations.size());
      GetRequest request;
      request.frames = FrameRange{0, ref->frame_count()};
      ASSERT_TRUE(reader->Get(*ref, request, PoseBuffer{rotations, {}, translations}).ok());
      ASSERT_EQ(std::memcmp(rotations.data(), motions[i].rotations.data(),
                            rotations.size() * sizeof(Quat)),
                0);
    }
  };
  read_everything();
  // Held for the whole run: a ref and a view of the first file.
  std::optional<MotionRef> held_ref = *reader->Find("base/0");
  std::optional<RotationView> held_view = *reader->Rotations(*held_ref, 3, {0, 500});
  const Resident resident_before = ResidentNow();
  const FileMappings mappings_before = MappingsOfFile(path);
  ASSERT_EQ(mappings_before.count, 1u);

  int done[2], ack[2];
  ASSERT_EQ(::pipe(done), 0);
  ASSERT_EQ(::pipe(ack), 0);
  pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::close(done[0]);
    ::close(ack[1]);
    RunCompactingWriter(path, done[1], ack[0]);
  }
  ::close(done[1]);
  ::close(ack[0]);
  ASSERT_EQ(::fcntl(done[0], F_SETFL, O_NONBLOCK), 0);

  size_t most_mappings = 0;
  uint64_t most_mapped = 0;
  Resident most_resident = resident_before;
  auto sample = [&] {
    FileMappings now = MappingsOfFile(path);
    most_mappings = std::max(most_mappings, now.count);
    most_mapped = std::max(most_mapped, now.bytes);
    const Resident now_resident = ResidentNow();
    most_resident.total = std::max(most_resident.total, now_resident.total);
    most_resident.files = std::max(most_resident.files, now_resident.files);
  };
  int compactions_seen = 0;
  bool writer_done = false;
  for (int refresh = 0; refresh < kRefreshes || !writer_done; ++refresh) {
    ASSERT_TRUE(reader->Refresh().ok());
    char token = 0;
    ssize_t got = writer_done ? 0 : ::read(done[0], &token, 1);
    if (got == 1) {
      // The writer has renamed a compacted file over the path: move onto it,
      // read all of it, and let the writer go on.
      ASSERT_TRUE(reader->Refresh().ok());
      read_everything();
      ++compactions_seen;
      sample();
      ASSERT_EQ(::write(ack[1], &token, 1), 1);
    } else if (got == 0) {
      writer_done = true;
    }
    if (refresh % 4096 == 0) sample();
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
      << "writer failed with " << (WIFEXITED(status) ? WEXITSTATUS(status) : -1);
  ::close(done[0]);
  ::close(ack[1]);
  ASSERT_EQ(compactions_seen, kCommits / kCompactEvery);
  ASSERT_TRUE(reader->Refresh().ok());
  EXPECT_EQ(reader->Keys().size(), size_t{kBaseMotions + kCommits});

  const int64_t total_growth = int64_t(most_resident.total) - int64_t(resident_before.total);
  const int64_t file_growth = int64_t(most_resident.files) - int64_t(resident_before.files);
  std::printf(
      "most mappings %zu, most mapped %llu bytes, resident growth %lld bytes (file pages "
      "%lld)\n",
      most_mappings, static_cast<unsigned long long>(most_mapped),
      static_cast<long long>(total_growth), static_cast<long long>(file_growth));
  // At most the held first file and the current one (and, for a moment inside
  // Refresh, none more): one mapping per file moved through would be 21.
  EXPECT_LE(most_mappings, 2u) << "mappings of " << path;
  EXPECT_LE(most_mapped, 2 * mappings_before.bytes + (uint64_t{32} << 20));
  // Each file read whole is about 2.3 MB resident while mapped: keeping all
  // 21 adds 45 MiB (measured on the code that did). Counted: 2.5 MiB in
  // Release, 11 MiB under TSan (its shadow memory).
  EXPECT_LT(file_growth, int64_t{16} << 20) << "file pages resident grew by " << file_growth;
  if (!kHeapIsQuarantined) {
    EXPECT_LT(total_growth, int64_t{24} << 20) << "resident set grew by " << total_growth;
  }

  // The view of the first file, renamed over 20 times since, is still right.
  for (uint32_t f = 0; f < held_view->size(); ++f) {
    ASSERT_TRUE(SameBits((*held_view)[f], motions[0].rotation(f, 3))) << "frame " << f;
  }
  held_view.reset();
  EXPECT_EQ(MappingsOfFile(path).count, 2u) << "the ref alone still holds the first file";
  held_ref.reset();
  const FileMappings after = MappingsOfFile(path);
  EXPECT_EQ(after.count, 1u);
  EXPECT_EQ(std::count(after.inodes.begin(), after.inodes.end(), first_inode), 0)
      << "the first file is still mapped after its last view and ref went";
}

}  // namespace
}  // namespace mocapdb::testing
