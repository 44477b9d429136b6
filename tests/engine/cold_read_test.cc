// Cold reads (spec/format.md 6.5): a Get whose bytes are not in the page
// cache returns the same numbers in every layout, and reads the bytes it was
// asked for, not the read-around of its neighbours (the map is MADV_RANDOM;
// a sparse plan's ranges are advised, a dense one is staged with one pread:
// cold_read_staging_test.cc).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <string>
#include <vector>

#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/database.h"
#include "tests/support/database_test_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

// Drops the file's pages from the page cache (pages mapped by this process
// stay); false where the file system keeps them (tmpfs).
bool DropColdReadFile(const std::filesystem::path& path) {
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  bool dropped = ::fdatasync(fd) == 0 && ::posix_fadvise(fd, 0, 0, POSIX_FADV_DONTNEED) == 0;
  ::close(fd);
  return dropped;
}

// The resident pages of the bytes [data, data + bytes) of a mapping.
size_t ResidentPagesOf(const void* data, size_t bytes, size_t* pages) {
  const uintptr_t page = uintptr_t(::sysconf(_SC_PAGESIZE));
  const uintptr_t start = reinterpret_cast<uintptr_t>(data) / page * page;
  const uintptr_t end = reinterpret_cast<uintptr_t>(data) + bytes;
  std::vector<unsigned char> flags((end - start + page - 1) / page);
  EXPECT_EQ(::mincore(reinterpret_cast<void*>(start), end - start, flags.data()), 0);
  *pages = flags.size();
  size_t resident = 0;
  for (unsigned char flag : flags) resident += flag & 1;
  return resident;
}

TEST(ColdReads, EveryLayoutReturnsTheSameNumbersCold) {
  TempDir dir;
  const auto path = dir / "cold.mocap";
  RandomMotionOptions options;
  options.min_joints = 8;
  options.min_frames = 500;
  options.max_frames = 900;
  const Motion motion = RandomMotion(41, options);
  const std::vector<Layout> layouts = AllLayouts();
  {
    auto writer = OpenWriter(path);
    for (size_t i = 0; i < layouts.size(); ++i) {
      ASSERT_TRUE(writer->Put(NumberedKey("m", i), motion, layouts[i]).ok());
    }
    ASSERT_TRUE(writer->Commit().ok());
  }
  for (size_t i = 0; i < layouts.size(); ++i) {
    for (bool verify : {false, true}) {
      SCOPED_TRACE(LayoutName(layouts[i]) + (verify ? " verified" : ""));
      auto reader = OpenReader(path);
      if (!DropColdReadFile(path)) GTEST_SKIP() << "the temp dir keeps its pages (tmpfs)";
      auto ref = reader->Find(NumberedKey("m", i));
      ASSERT_TRUE(ref.ok()) << ref.status().ToString();
      const FrameRange range{motion.frame_count / 3, motion.frame_count - 7};
      Motion out;
      out.skeleton = motion.skeleton;
      out.frame_time = motion.frame_time;
      out.frame_count = range.size();
      out.rotations.resize(size_t{range.size()} * motion.joint_count());
      out.translations.resize(size_t{range.size()} * motion.translated_count());
      GetRequest request;
      request.frames = range;
      request.verify_checksums = verify;
      PoseBuffer buffer;
      buffer.rotations = out.rotations;
      buffer.translations = out.translations;
      Status status = reader->Get(*ref, request, buffer);
      ASSERT_TRUE(status.ok()) << status.ToString();
      ExpectSameFrames(motion, range, out);
    }
  }
}

TEST(ColdReads, OneJointOfAByJointMotionReadsThatJointOnly) {
  TempDir dir;
  const auto path = dir / "joints.mocap";
  constexpr uint32_t kJoints = 38;
  constexpr uint32_t kFrames = 4000;  // 64 KiB a joint
  const Motion motion = synth::GenerateMotion(synth::SkeletonWithJoints(kJoints), kFrames, 5);
  {
    auto writer = OpenWriter(path);
    ASSERT_TRUE(writer->Put("walk", motion, *ParseAccessMode("joint")).ok());
    ASSERT_TRUE(writer->Commit().ok());
  }
  auto reader = OpenReader(path);
  if (!DropColdReadFile(path)) GTEST_SKIP() << "the temp dir keeps its pages (tmpfs)";
  auto ref = reader->Find("walk");
  ASSERT_TRUE(ref.ok()) << ref.status().ToString();
  // Views only point into the map: making them reads nothing.
  auto asked = reader->Rotations(*ref, 20, {0, kFrames});
  auto far_before = reader->Rotations(*ref, 4, {0, kFrames});
  auto far_after = reader->Rotations(*ref, 36, {0, kFrames});
  ASSERT_TRUE(asked.ok() && far_before.ok() && far_after.ok());
  ASSERT_EQ(asked->ContiguousFrom(0), kFrames);

  const uint32_t joint = 20;
  std::vector<Quat> rotations(kFrames);
  GetRequest request;
  request.frames = {0, kFrames};
  request.joints = std::span<const uint32_t>(&joint, 1);
  PoseBuffer buffer;
  buffer.rotations = rotations;
  ASSERT_TRUE(reader->Get(*ref, request, buffer).ok());
  for (uint32_t f = 0; f < kFrames; ++f) {
    ASSERT_TRUE(SameBits(rotations[f], motion.rotation(f, joint))) << "frame " << f;
  }
  size_t pages = 0;
  EXPECT_EQ(ResidentPagesOf(asked->Pointer(0), kFrames * sizeof(Quat), &pages), pages);
  // 16 joints (1 MiB) away on either side: no read-around reached them.
  EXPECT_EQ(ResidentPagesOf(far_before->Pointer(0), kFrames * sizeof(Quat), &pages), 0u);
  EXPECT_EQ(ResidentPagesOf(far_after->Pointer(0), kFrames * sizeof(Quat), &pages), 0u);
}

}  // namespace
}  // namespace mocapdb::testing
