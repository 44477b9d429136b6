// Issue 12 part A at the engine level (in the reliability suite): compaction's temporary and its
// two superblocks, superblock damage that must not roll back silently, reads of motions that
// declare far more frames than the file holds, 0-frame motions under zstd, and address-space
// reservation in proportion to the file.
#include <errno.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "base/fault_injection.h"
#include "engine/file_io.h"
#include "engine/mapped_file.h"
#include "format/checksum.h"
#include "format/file_format.h"
#include "mocapdb/database.h"
#include "tests/support/database_test_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

namespace fs = std::filesystem;
namespace ff = file_format;

// `frames` frames of a 3-joint motion whose every column is constant.
Motion ConstantMotion(uint32_t frames) {
  Motion motion;
  motion.skeleton = ThreeJointSkeleton();
  motion.frame_time = 1.0 / 120;
  motion.frame_count = frames;
  motion.rotations.assign(size_t{frames} * motion.joint_count(), Quat{1, 0, 0, 0});
  motion.translations.assign(size_t{frames} * motion.translated_count(), Vec3{1, 2, 3});
  return motion;
}

std::string KeyNumber(int c) {
  std::string key = "m";  // appended, not "m" + ...: GCC 12 warns falsely (-Wrestrict) there
  key += std::to_string(c);
  return key;
}

void MakeDatabase(const fs::path& path, int commits) {
  auto db = Database::Open(path.string(), {.read_only = false, .create_if_missing = true});
  ASSERT_TRUE(db.ok()) << db.status().ToString();
  for (int c = 0; c < commits; ++c) {
    ASSERT_TRUE((*db)->Put(KeyNumber(c), RandomMotion(c + 1), MakeLayout("frame:10")).ok());
    ASSERT_TRUE((*db)->Commit().ok());
  }
}

size_t EntriesIn(const fs::path& dir) {
  return static_cast<size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

ff::Superblock SlotOf(const std::string& bytes, uint64_t slot) {
  ff::Superblock sb;
  std::memcpy(&sb, bytes.data() + slot * ff::kSuperblockSlotSize, sizeof(sb));
  return sb;
}

bool Sound(const ff::Superblock& sb) {
  return std::memcmp(sb.magic, ff::kMagic.data(), ff::kMagic.size()) == 0 &&
         Checksum64(&sb, ff::kSuperblockChecksummedBytes, ChecksumSeed::kSuperblock) == sb.checksum;
}

// The slot holding the newest sound superblock.
uint64_t NewestSlot(const std::string& bytes) {
  return SlotOf(bytes, 0).generation > SlotOf(bytes, 1).generation ? 0 : 1;
}

void FlipBit(const fs::path& path, uint64_t offset, int bit) {
  std::string bytes = ReadFileOrDie(path);
  bytes[offset] = static_cast<char>(bytes[offset] ^ (1 << bit));
  WriteFileOrDie(path, bytes);
}

TEST(CompactSafety, ALinkPlantedBesideTheDatabaseIsNeverFollowed) {
  TempDir dir;
  const fs::path path = dir / "db.mocap";
  MakeDatabase(path, 2);
  // The old temporary name, and a victim it pointed at.
  WriteFileOrDie(dir / "victim", "precious");
  fs::create_symlink(dir / "victim", dir / "db.mocap.compact");
  auto db = Database::Open(path.string(), {.read_only = false, .create_if_missing = false});
  ASSERT_TRUE(db.ok());
  ASSERT_TRUE((*db)->Compact().ok());
  EXPECT_EQ(ReadFileOrDie(dir / "victim"), "precious");
  EXPECT_FALSE(fs::is_symlink(path));
  EXPECT_EQ(EntriesIn(dir.path()), 3u);  // db, victim, the untouched link
}

TEST(CompactSafety, ThroughASymlinkTheRealFileIsReplacedAndTheLinkKept) {
  TempDir dir;
  fs::create_directory(dir / "real");
  const fs::path real = dir / "real" / "db.mocap";
  MakeDatabase(real, 3);
  ::chmod(real.c_str(), 0600);
  const fs::path link = dir / "link.mocap";
  fs::create_symlink(real, link);
  uint64_t generation = 0;
  {
    auto db = Database::Open(link.string(), {.read_only = false, .create_if_missing = false});
    ASSERT_TRUE(db.ok());
    ASSERT_TRUE((*db)->Compact().ok());
    generation = (*db)->Stats().generation;
  }
  EXPECT_TRUE(fs::is_symlink(link));
  struct stat st;
  ASSERT_EQ(::stat(real.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0600u) << "compaction changed the mode";
  auto reader = Database::Open(real.string());
  ASSERT_TRUE(reader.ok());
  EXPECT_EQ((*reader)->Stats().generation, generation) << "the real file was left behind";
  EXPECT_EQ((*reader)->Keys().size(), 3u);
  EXPECT_EQ(EntriesIn(dir / "real"), 1u);
}

TEST(CompactSafety, AFailureAtAnyWriteLeavesNoTemporaryAndTheDatabaseIntact) {
  TempDir dir;
  const fs::path path = dir / "db.mocap";
  MakeDatabase(path, 3);
  std::vector<std::string> keys;
  {
    auto reader = Database::Open(path.string());
    ASSERT_TRUE(reader.ok());
    keys = (*reader)->Keys();
  }
  for (uint64_t call = 0;; ++call) {
    auto db = Database::Open(path.string(), {.read_only = false, .create_if_missing = false});
    ASSERT_TRUE(db.ok()) << call << ": " << db.status().ToString();
    ArmFileFault(FileFault::FailWith(call, ENOSPC));
    Status status = (*db)->Compact();
    DisarmFileFault();
    if (status.ok()) break;  // past the last file call
    EXPECT_TRUE(status.IsIOError()) << call << ": " << status.ToString();
    EXPECT_EQ(EntriesIn(dir.path()), 1u) << call << ": a temporary was left behind";
    db->reset();
    // Failed before the rename: the old bytes; after it (the directory's
    // fsync): the compacted file. Either way every motion, and sound.
    auto reader = Database::Open(path.string());
    ASSERT_TRUE(reader.ok()) << call << ": " << reader.status().ToString();
    EXPECT_EQ((*reader)->Keys(), keys) << call;
    EXPECT_TRUE((*reader)->Check().ok()) << call;
    ASSERT_LT(call, 1000u);
  }
  EXPECT_EQ(EntriesIn(dir.path()), 1u);
}

TEST(CompactSafety, ACompactedFileHasTwoSoundSuperblocks) {
  TempDir dir;
  const fs::path path = dir / "db.mocap";
  MakeDatabase(path, 3);
  {
    auto db = Database::Open(path.string(), {.read_only = false, .create_if_missing = false});
    ASSERT_TRUE(db.ok() && (*db)->Compact().ok());
  }
  const std::string bytes = ReadFileOrDie(path);
  ASSERT_TRUE(Sound(SlotOf(bytes, 0)) && Sound(SlotOf(bytes, 1)));
  // Either one damaged, the other still opens the same motions.
  for (uint64_t slot : {0, 1}) {
    const fs::path copy = dir / ("copy" + std::to_string(slot));
    WriteFileOrDie(copy, bytes);
    FlipBit(copy, slot * ff::kSuperblockSlotSize + 30, 3);
    auto reader = Database::Open(copy.string());
    ASSERT_TRUE(reader.ok()) << slot << ": " << reader.status().ToString();
    EXPECT_EQ((*reader)->Keys().size(), 3u);
    EXPECT_FALSE((*reader)->Check().ok()) << slot << ": the damaged slot went unreported";
  }
}

TEST(SuperblockDamage, AFlippedBitInTheNewestIsReportedWithTheLostGeneration) {
  TempDir dir;
  const fs::path path = dir / "db.mocap";
  MakeDatabase(path, 3);  // generations 2, 3, 4
  const std::string bytes = ReadFileOrDie(path);
  const uint64_t newest = NewestSlot(bytes);
  const uint64_t lost = SlotOf(bytes, newest).generation;
  // Every field of the superblock, one bit each: never a silent rollback.
  for (uint64_t offset : {16, 24, 60, 100, 200, 250}) {
    WriteFileOrDie(path, bytes);
    FlipBit(path, newest * ff::kSuperblockSlotSize + offset, 1);
    auto reader = Database::Open(path.string());
    ASSERT_TRUE(reader.ok()) << offset << ": " << reader.status().ToString();
    std::vector<std::string> problems;
    Status check = (*reader)->Check(&problems);
    ASSERT_TRUE(check.IsCorruption()) << offset << ": check passed a damaged superblock";
    ASSERT_EQ(problems.size(), 1u);
    EXPECT_NE(problems[0].find("offset " + std::to_string(newest * ff::kSuperblockSlotSize)),
              std::string::npos)
        << problems[0];
    if (offset != 16) {  // with the generation itself flipped, it is "a generation after 3"
      EXPECT_NE(problems[0].find("generation " + std::to_string(lost) + " is lost"),
                std::string::npos)
          << problems[0];
    }
    auto writer = Database::Open(path.string(), {.read_only = false, .create_if_missing = false});
    EXPECT_TRUE(writer.status().IsCorruption())
        << offset << ": a writer would cut commit " << lost << " off";
  }
  // The explicit repair gives that commit up and makes both slots sound.
  std::vector<std::string> repaired;
  ASSERT_TRUE(Database::RepairSuperblocks(path.string(), &repaired).ok());
  ASSERT_EQ(repaired.size(), 1u);
  auto writer = Database::Open(path.string(), {.read_only = false, .create_if_missing = false});
  ASSERT_TRUE(writer.ok()) << writer.status().ToString();
  EXPECT_TRUE((*writer)->Check().ok());
  EXPECT_EQ((*writer)->Keys().size(), 2u);  // the third motion's commit was the one lost
}

TEST(SuperblockDamage, DamageInTheOlderSlotIsReportedButLosesNothing) {
  TempDir dir;
  const fs::path path = dir / "db.mocap";
  MakeDatabase(path, 3);
  const uint64_t older = 1 - NewestSlot(ReadFileOrDie(path));
  FlipBit(path, older * ff::kSuperblockSlotSize + 100, 5);
  auto reader = Database::Open(path.string());
  ASSERT_TRUE(reader.ok());
  std::vector<std::string> problems;
  EXPECT_TRUE((*reader)->Check(&problems).IsCorruption());
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("nothing is lost"), std::string::npos) << problems[0];
  // A writer may go on: its next commit rewrites that slot.
  auto writer = Database::Open(path.string(), {.read_only = false, .create_if_missing = false});
  ASSERT_TRUE(writer.ok()) << writer.status().ToString();
  ASSERT_TRUE((*writer)->Put("more", RandomMotion(9), MakeLayout("full")).ok());
  ASSERT_TRUE((*writer)->Commit().ok());
  EXPECT_TRUE((*writer)->Check().ok());
}

// Rewrites the entry of the only motion of `path` to declare `frames` frames
// (ByFrame:10, constant columns: no chunk depends on the count), with a valid
// entry checksum, as a hostile writer could.
void DeclareFrames(const fs::path& path, uint32_t frames) {
  std::string bytes = ReadFileOrDie(path);
  const ff::Superblock sb = SlotOf(bytes, NewestSlot(bytes));
  ASSERT_EQ(sb.entries.count, 1u);
  ff::MotionEntry entry;
  std::memcpy(&entry, bytes.data() + sb.entries.offset, sizeof(entry));
  ASSERT_EQ(entry.varying_count, 0u);
  entry.frame_count = frames;
  entry.block_count = static_cast<uint32_t>((uint64_t{frames} + 9) / 10);
  entry.fragment_count = entry.block_count;  // ByFrame: one fragment per block
  entry.entry_checksum = Checksum64(&entry, ff::kEntryChecksummedBytes, ChecksumSeed::kEntry);
  std::memcpy(bytes.data() + sb.entries.offset, &entry, sizeof(entry));
  WriteFileOrDie(path, bytes);
}

TEST(HugeDeclaredMotion, ReadsAreBoundedByTheRequestOrRefused) {
  TempDir dir;
  const fs::path path = dir / "db.mocap";
  {
    auto db = Database::Open(path.string(), {.read_only = false, .create_if_missing = true});
    ASSERT_TRUE(db.ok());
    ASSERT_TRUE((*db)->Put("huge", ConstantMotion(20), MakeLayout("frame:10")).ok());
    ASSERT_TRUE((*db)->Commit().ok());
  }
  DeclareFrames(path, 0xFFFFFFFFu);
  auto db = Database::Open(path.string());
  ASSERT_TRUE(db.ok()) << db.status().ToString();
  auto ref = (*db)->Find("huge");
  ASSERT_TRUE(ref.ok()) << ref.status().message();
  ASSERT_EQ(ref->frame_count(), 0xFFFFFFFFu);
  auto whole = (*db)->ReadMotion(*ref, {0, ref->frame_count()});
  EXPECT_TRUE(whole.status().IsInvalidArgument()) << whole.status().ToString();
  auto tail = (*db)->ReadMotion(*ref, {0xFFFFFFF0u, 0xFFFFFFFFu});
  ASSERT_TRUE(tail.ok()) << tail.status().ToString();
  EXPECT_EQ(tail->rotations.size(), 15u * 3);
  EXPECT_EQ(tail->rotations.back().w, 1.0f);
  EXPECT_TRUE((*db)->Check().ok());
}

TEST(ZeroFrames, ZstdByFrameAndByJointAndFrameStoreAndReadAnEmptyMotion) {
  TempDir dir;
  auto db = Database::Open((dir / "db").string(), {.read_only = false, .create_if_missing = true});
  ASSERT_TRUE(db.ok());
  for (const char* mode : {"frame:10", "joint-frame:10", "full", "joint"}) {
    ASSERT_TRUE((*db)->Put(mode, ConstantMotion(0), MakeLayout(mode, "zstd")).ok()) << mode;
  }
  ASSERT_TRUE((*db)->Commit().ok());
  for (const char* mode : {"frame:10", "joint-frame:10", "full", "joint"}) {
    auto ref = (*db)->Find(mode);
    ASSERT_TRUE(ref.ok()) << mode;
    auto motion = (*db)->ReadMotion(*ref, {0, 0});
    ASSERT_TRUE(motion.ok()) << mode << ": " << motion.status().ToString();
    EXPECT_EQ(motion->frame_count, 0u);
  }
  EXPECT_TRUE((*db)->Check().ok());
}

TEST(AddressSpace, ASmallDatabaseReservesInProportionToItsSize) {
  TempDir dir;
  const fs::path path = dir / "db.mocap";
  MakeDatabase(path, 2);
  auto file = internal::File::Open(path.string(), false, false);
  ASSERT_TRUE(file.ok());
  auto map = internal::MappedFile::Map(*file, *file->Size());
  ASSERT_TRUE(map.ok());
  EXPECT_LE((*map)->reserved(), internal::MappedFile::kMinReservedBytes);
#if !defined(__SANITIZE_ADDRESS__)
  // Under an address-space limit of about 1 GB (ulimit -v 1000000), a reader
  // opens it (before, every reader reserved 1 GiB and failed).
  pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    struct rlimit limit {
      1000000ull * 1024, 1000000ull * 1024
    };
    if (::setrlimit(RLIMIT_AS, &limit) != 0) _exit(3);
    auto reader = Database::Open(path.string());
    _exit(reader.ok() && (*reader)->Keys().size() == 2 ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
#endif
}

}  // namespace
}  // namespace mocapdb::testing
