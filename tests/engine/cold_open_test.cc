// A cold open and Find read what they use and nothing in proportion to the
// number of motions (spec/format.md 6.1): counted in pages of the file that
// are in the page cache afterwards (mincore), not timed.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <string>
#include <vector>

#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/database.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

constexpr uint32_t kMotions = 20000;  // a directory of 640 KiB and entries of 2.5 MiB

// "m<index>" (built by appending: GCC 12 warns falsely on "m" + std::to_string).
std::string KeyOf(uint32_t index) {
  std::string key = "m";
  return key.append(std::to_string(index));
}

// Writes back and drops every cached page of `path`; false if the file system keeps them.
bool DropCachedPages(const std::string& path) {
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  bool dropped = ::fdatasync(fd) == 0 && ::posix_fadvise(fd, 0, 0, POSIX_FADV_DONTNEED) == 0;
  ::close(fd);
  return dropped;
}

// {pages of `path` in the page cache, pages of the file}, or {-1, 0} on error.
std::pair<int64_t, int64_t> CachedPages(const std::string& path) {
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return {-1, 0};
  struct stat info {};
  if (::fstat(fd, &info) != 0) {
    ::close(fd);
    return {-1, 0};
  }
  const size_t length = static_cast<size_t>(info.st_size);
  void* map = ::mmap(nullptr, length, PROT_READ, MAP_SHARED, fd, 0);
  ::close(fd);
  if (map == MAP_FAILED) return {-1, 0};
  const size_t page = static_cast<size_t>(::sysconf(_SC_PAGESIZE));
  std::vector<unsigned char> flags((length + page - 1) / page);
  const int code = ::mincore(map, length, flags.data());
  ::munmap(map, length);
  if (code != 0) return {-1, 0};
  int64_t cached = 0;
  for (unsigned char flag : flags) cached += flag & 1;
  return {cached, static_cast<int64_t>(flags.size())};
}

TEST(ColdOpen, OpenFindAndGetReadAFewPagesOfALargeFile) {
  TempDir dir;
  const std::string path = (dir / "many.mocapdb").string();
  {
    OpenOptions options;
    options.read_only = false;
    options.create_if_missing = true;
    auto db = Database::Open(path, options);
    ASSERT_TRUE(db.ok()) << db.status().ToString();
    auto skeleton = synth::SkeletonWithJoints(8);
    for (uint32_t i = 0; i < kMotions; ++i) {
      Status put = (*db)->Put(KeyOf(i), synth::GenerateMotion(skeleton, 8, i), Layout{});
      ASSERT_TRUE(put.ok()) << put.ToString();
    }
    Status committed = (*db)->Commit();
    ASSERT_TRUE(committed.ok()) << committed.ToString();
  }
  if (!DropCachedPages(path) || CachedPages(path).first != 0) {
    GTEST_SKIP() << path << ": this file system keeps the file's pages cached; nothing to count";
  }

  auto db = Database::Open(path);
  ASSERT_TRUE(db.ok()) << db.status().ToString();
  auto ref = (*db)->Find(KeyOf(kMotions / 2 + 7));
  ASSERT_TRUE(ref.ok()) << ref.status().ToString();
  std::vector<Quat> rotations(size_t{ref->frame_count()} * ref->joint_count());
  GetRequest request;
  request.frames = FrameRange{0, ref->frame_count()};
  request.verify_checksums = true;
  Status got = (*db)->Get(*ref, request, PoseBuffer{rotations, {}, {}});
  ASSERT_TRUE(got.ok()) << got.ToString();
  const Motion source = synth::GenerateMotion(synth::SkeletonWithJoints(8), 8, kMotions / 2 + 7);
  EXPECT_EQ(rotations, source.rotations);

  // Superblocks, skeleton and section tables, one directory page, one entry
  // page, the extent: about ten pages, plus the kernel's small read-ahead of
  // the superblocks' pread. Reading the directory and entry table at open
  // would cache 800 pages; one read-around of a fault, up to 2,048.
  auto [cached, pages] = CachedPages(path);
  ASSERT_GE(cached, 0);
  EXPECT_GT(pages, 7000);
  EXPECT_LE(cached, 64) << "of " << pages << " pages";
}

}  // namespace
}  // namespace mocapdb::testing
