// Staged cold reads (engine/read_advice.h, spec/format.md 6.5): a Get whose
// bytes are not mapped and fill most of the motion's extent reads that extent
// with one pread instead of faulting the map, returns the same numbers, and
// reports damage at the same file offset as a read from the map; a read of
// mapped bytes makes no system call.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "engine/motion_ref_access.h"
#include "mocapdb/database.h"
#include "tests/support/database_test_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

constexpr uint32_t kStagedJoints = 24;
constexpr uint32_t kStagedFrames = 3000;  // 1.15 MB of rotations, about 280 pages

// Drops the file's pages from the page cache (pages mapped by this process
// stay); false where the file system keeps them (tmpfs).
bool DropStagedReadFile(const std::filesystem::path& path) {
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  bool dropped = ::fdatasync(fd) == 0 && ::posix_fadvise(fd, 0, 0, POSIX_FADV_DONTNEED) == 0;
  ::close(fd);
  return dropped;
}

// This thread's read system calls, bytes they returned, and page faults.
struct ThreadIo {
  uint64_t reads = 0;
  uint64_t bytes = 0;
  uint64_t faults = 0;
};
ThreadIo ThreadIoNow() {
  ThreadIo io;
  std::ifstream in("/proc/thread-self/io");
  std::string name;
  uint64_t value = 0;
  while (in >> name >> value) {
    if (name == "syscr:") io.reads = value;
    if (name == "rchar:") io.bytes = value;
  }
  rusage usage{};
  ::getrusage(RUSAGE_THREAD, &usage);
  io.faults = uint64_t(usage.ru_minflt) + uint64_t(usage.ru_majflt);
  return io;
}
// What `work` read and faulted, less what reading the counters costs.
template <typename Work>
ThreadIo IoOf(Work&& work) {
  const ThreadIo a = ThreadIoNow();
  const ThreadIo b = ThreadIoNow();
  work();
  const ThreadIo c = ThreadIoNow();
  return {(c.reads - b.reads) - (b.reads - a.reads), (c.bytes - b.bytes) - (b.bytes - a.bytes),
          c.faults - b.faults};
}

// Every column varying, so that the motion's data is its whole pose bytes.
Motion VaryingMotion(uint64_t seed) {
  RandomMotionOptions options;
  options.min_joints = kStagedJoints;
  options.max_joints = kStagedJoints;
  options.min_frames = kStagedFrames;
  options.max_frames = kStagedFrames;
  options.constant_chance = 0.0;
  return RandomMotion(seed, options);
}

struct WholeGet {
  std::vector<Quat> rotations;
  std::vector<Vec3> translations;
  GetRequest request;
  PoseBuffer buffer;
  explicit WholeGet(const Motion& motion, bool verify)
      : rotations(size_t{motion.frame_count} * motion.joint_count(), Quat{}),
        translations(size_t{motion.frame_count} * motion.translated_count(), Vec3{}) {
    request.frames = {0, motion.frame_count};
    request.verify_checksums = verify;
    buffer.rotations = rotations;
    buffer.translations = translations;
  }
};

// Reads every stored byte of `ref`'s uncompressed columns through views,
// which maps their pages.
void MapEveryColumn(const Database& reader, const MotionRef& ref, const Motion& motion) {
  volatile float sink = 0;  // keeps every load
  for (uint32_t joint = 0; joint < motion.joint_count(); ++joint) {
    auto view = reader.Rotations(ref, joint, {0, motion.frame_count});
    ASSERT_TRUE(view.ok());
    for (uint32_t f = 0; f < motion.frame_count; ++f) sink = (*view)[f].w;
  }
  for (uint32_t slot = 0; slot < motion.translated_count(); ++slot) {
    auto view = reader.Translations(ref, slot, {0, motion.frame_count});
    ASSERT_TRUE(view.ok());
    for (uint32_t f = 0; f < motion.frame_count; ++f) sink = (*view)[f].x;
  }
  static_cast<void>(sink);
}

// The entry of `key`'s motion, as stored.
file_format::MotionEntry EntryOf(const Database& db, const std::string& key) {
  auto ref = db.Find(key);
  EXPECT_TRUE(ref.ok());
  return internal::MotionRefAccess::snapshot(*ref)->RawEntry(
      internal::MotionRefAccess::entry_index(*ref));
}

TEST(StagedColdReads, AnUnmappedWholeMotionIsOnePreadOfItsExtent) {
  TempDir dir;
  const auto path = dir / "staged.mocap";
  const Motion motion = VaryingMotion(7);
  const uint64_t pose_bytes = uint64_t{kStagedFrames} * (kStagedJoints * sizeof(Quat) +
                                                         motion.translated_count() * sizeof(Vec3));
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
      // Twice: the first read also grows this thread's buffers (their new
      // pages fault), the second is measured.
      ThreadIo io;
      for (int round = 0; round < 2; ++round) {
        auto reader = OpenReader(path);
        auto ref = reader->Find(NumberedKey("m", i));
        ASSERT_TRUE(ref.ok()) << ref.status().ToString();
        if (!DropStagedReadFile(path)) GTEST_SKIP() << "the temp dir keeps its pages (tmpfs)";
        WholeGet get(motion, verify);
        Status status;
        io = IoOf([&] { status = reader->Get(*ref, get.request, get.buffer); });
        ASSERT_TRUE(status.ok()) << status.ToString();
        Motion out = motion;
        out.rotations = get.rotations;
        out.translations = get.translations;
        ExpectSameFrames(motion, {0, kStagedFrames}, out);
      }
      EXPECT_EQ(io.reads, 1u);
      EXPECT_LE(io.bytes, EntryOf(*OpenReader(path), NumberedKey("m", i)).extent_length);
      if (layouts[i].compression == Compression::kNone) {
        // The extent up to its last pose byte: header, checksum table, chunks.
        EXPECT_GE(io.bytes, pose_bytes);
        // The probe's page and the header's and table's, never the data's
        // hundreds of pages. (The zstd decoder's allocations fault too.)
        EXPECT_LE(io.faults, 8u);
      }
    }
  }
}

TEST(StagedColdReads, AReadOfMappedBytesMakesNoSystemCall) {
  TempDir dir;
  const auto path = dir / "mapped.mocap";
  const Motion motion = VaryingMotion(8);
  {
    auto writer = OpenWriter(path);
    ASSERT_TRUE(writer->Put("walk", motion, MakeLayout("full")).ok());
    ASSERT_TRUE(writer->Commit().ok());
  }
  auto reader = OpenReader(path);
  auto ref = reader->Find("walk");
  ASSERT_TRUE(ref.ok()) << ref.status().ToString();
  MapEveryColumn(*reader, *ref, motion);
  WholeGet get(motion, /*verify=*/true);
  Status status;
  const ThreadIo io = IoOf([&] { status = reader->Get(*ref, get.request, get.buffer); });
  ASSERT_TRUE(status.ok()) << status.ToString();
  EXPECT_EQ(io.reads, 0u);
}

void FlipByteAt(const std::filesystem::path& path, uint64_t offset) {
  int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
  ASSERT_GE(fd, 0);
  unsigned char byte = 0;
  ASSERT_EQ(::pread(fd, &byte, 1, off_t(offset)), 1);
  byte ^= 0x5a;
  ASSERT_EQ(::pwrite(fd, &byte, 1, off_t(offset)), 1);
  ::close(fd);
}

Status ColdVerifiedGet(const std::filesystem::path& path, const std::string& key,
                       const Motion& motion) {
  auto reader = OpenReader(path);
  auto ref = reader->Find(key);
  EXPECT_TRUE(ref.ok());
  if (!DropStagedReadFile(path)) return Status::NotSupported("tmpfs");
  WholeGet get(motion, /*verify=*/true);
  Status status = reader->Get(*ref, get.request, get.buffer);
  for (const Quat& q : get.rotations) EXPECT_TRUE(std::isnan(q.w)) << "not poisoned";
  return status;
}

TEST(StagedColdReads, DamageIsReportedAtTheOffsetAMapReadNames) {
  TempDir dir;
  const auto path = dir / "damaged.mocap";
  const Motion motion = VaryingMotion(9);
  uint64_t chunk_byte = 0;
  uint64_t fragment_byte = 0;
  uint64_t fragment_desc = 0;
  {
    auto writer = OpenWriter(path);
    ASSERT_TRUE(writer->Put("plain", motion, MakeLayout("full")).ok());
    ASSERT_TRUE(writer->Put("packed", motion, MakeLayout("full", "zstd:3")).ok());
    ASSERT_TRUE(writer->Commit().ok());
    const file_format::MotionEntry plain = EntryOf(*writer, "plain");
    const file_format::MotionEntry packed = EntryOf(*writer, "packed");
    ASSERT_EQ(FragmentCount(MakeLayout("full", "zstd:3"), kStagedFrames, kStagedJoints), 1u);
    chunk_byte = plain.extent_offset + plain.data_offset + plain.data_length / 2;
    fragment_byte = packed.extent_offset + packed.data_offset + packed.data_length / 2;
    fragment_desc = packed.extent_offset + packed.table_offset;
  }
  FlipByteAt(path, chunk_byte);
  FlipByteAt(path, fragment_byte);

  // The same damage read from the map: every data page mapped through views
  // first, so the read is neither staged nor advised.
  std::string from_map;
  {
    auto reader = OpenReader(path);
    auto ref = reader->Find("plain");
    ASSERT_TRUE(ref.ok());
    MapEveryColumn(*reader, *ref, motion);
    WholeGet get(motion, /*verify=*/true);
    Status status = reader->Get(*ref, get.request, get.buffer);
    ASSERT_TRUE(status.IsCorruption()) << status.ToString();
    from_map = status.ToString();
  }
  Status staged = ColdVerifiedGet(path, "plain", motion);
  if (staged.IsNotSupported()) GTEST_SKIP() << "the temp dir keeps its pages (tmpfs)";
  ASSERT_TRUE(staged.IsCorruption()) << staged.ToString();
  EXPECT_EQ(staged.ToString(), from_map);

  Status packed = ColdVerifiedGet(path, "packed", motion);
  ASSERT_TRUE(packed.IsCorruption()) << packed.ToString();
  EXPECT_NE(packed.ToString().find("offset " + std::to_string(fragment_desc) +
                                   " (motion 'packed', fragment 0)"),
            std::string::npos)
      << packed.ToString();
}

}  // namespace
}  // namespace mocapdb::testing
