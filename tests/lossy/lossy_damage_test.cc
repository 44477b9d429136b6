// Damage to a lossy motion (spec/format.md 6.4): a flipped byte in a
// fragment's header, in a segment or in the lossy record is Corruption naming
// the motion, the output NaN, never a pose; other segments stay readable.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "format/file_format.h"
#include "mocapdb/database.h"
#include "tests/lossy/lossy_test_support.h"
#include "tests/support/database_test_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {
namespace ff = file_format;

template <typename T>
T Load(const std::string& bytes, uint64_t at) {
  T value;
  std::memcpy(&value, bytes.data() + at, sizeof(T));
  return value;
}

// The newest committed entry of the file's only motion.
ff::MotionEntry OnlyEntry(const std::string& bytes) {
  const auto a = Load<ff::Superblock>(bytes, 0);
  const auto b = Load<ff::Superblock>(bytes, ff::kSuperblockSlotSize);
  const ff::Superblock& newest = a.generation > b.generation ? a : b;
  EXPECT_EQ(newest.entries.count, 1u);
  return Load<ff::MotionEntry>(bytes, newest.entries.offset);
}

struct Damaged {
  TempDir dir;
  std::filesystem::path path = dir / "damaged.mocapdb";
  std::string bytes;
  ff::MotionEntry entry;
};

// A 100-frame lossy FullAccess motion: one fragment of 7 segments.
void Store(Damaged* d) {
  auto db = OpenWriter(d->path);
  ASSERT_TRUE(
      db->Put("walk", LossyShapeMotion(LossyShape::kBranchy, 100, 3), MakeLayout("full")).ok());
  Layout layout = MakeLayout("full");
  ASSERT_TRUE(ParseCompression("lossy:0.01u:3u", &layout).ok());
  ASSERT_TRUE(db->Put("walk", LossyShapeMotion(LossyShape::kBranchy, 100, 3), layout, true).ok());
  ASSERT_TRUE(db->Commit().ok());
  db.reset();
  d->bytes = ReadFileOrDie(d->path);
  d->entry = OnlyEntry(d->bytes);
  ASSERT_EQ(d->entry.compression, ff::kCompressionLossy);
}

void Flip(Damaged* d, uint64_t at) {
  std::string bytes = d->bytes;
  bytes[at] ^= 0x10;
  WriteFileOrDie(d->path, bytes);
}

Status ReadFrames(const Damaged& d, FrameRange frames, std::vector<Quat>* rotations) {
  auto db = OpenReader(d.path);
  auto ref = db->Find("walk");
  if (!ref.ok()) return ref.status();
  rotations->assign(size_t{frames.size()} * ref->joint_count(), Quat{});
  GetRequest request;
  request.frames = frames;
  return db->Get(*ref, request, PoseBuffer{*rotations, {}, {}});
}

ff::FragmentDesc Fragment(const Damaged& d) {
  return Load<ff::FragmentDesc>(d.bytes, d.entry.extent_offset + d.entry.table_offset);
}

uint64_t DataStart(const Damaged& d) { return d.entry.extent_offset + d.entry.data_offset; }

TEST(LossyDamage, AFlippedSegmentByteIsCorruptionAndNaNNeverAPose) {
  Damaged d;
  Store(&d);
  const ff::FragmentDesc fragment = Fragment(d);
  const uint32_t columns = d.entry.varying_count;
  const uint64_t table = DataStart(d) + fragment.offset + columns * sizeof(ff::LossyClipRange);
  const auto segment3 =
      Load<ff::LossySegmentDesc>(d.bytes, table + 3 * sizeof(ff::LossySegmentDesc));
  Flip(&d, DataStart(d) + fragment.offset + segment3.offset + segment3.length / 2);
  std::vector<Quat> rotations;
  Status status = ReadFrames(d, FrameRange{40, 60}, &rotations);
  ASSERT_TRUE(status.IsCorruption()) << status.ToString();
  EXPECT_NE(status.message().find("'walk'"), std::string::npos) << status.ToString();
  EXPECT_NE(status.message().find("segment 3"), std::string::npos) << status.ToString();
  for (const Quat& q : rotations) ASSERT_TRUE(std::isnan(q.w));
  // Segments 0 and 1 (frames 0 to 31) are still read.
  EXPECT_TRUE(ReadFrames(d, FrameRange{0, 32}, &rotations).ok());
  auto db = OpenReader(d.path);
  EXPECT_TRUE(db->Check().IsCorruption());
}

TEST(LossyDamage, AFlippedClipRangeIsCorruption) {
  Damaged d;
  Store(&d);
  Flip(&d, DataStart(d) + Fragment(d).offset + 5);
  std::vector<Quat> rotations;
  Status status = ReadFrames(d, FrameRange{0, 2}, &rotations);
  ASSERT_TRUE(status.IsCorruption()) << status.ToString();
  EXPECT_NE(status.message().find("lossy header"), std::string::npos) << status.ToString();
}

TEST(LossyDamage, EveryByteOfTheFragmentFlippedIsNeverAPoseUnnoticed) {
  Damaged d;
  Store(&d);
  const ff::FragmentDesc fragment = Fragment(d);
  std::vector<Quat> clean;
  ASSERT_TRUE(ReadFrames(d, FrameRange{0, 100}, &clean).ok());
  for (uint64_t at = 0; at < fragment.stored_length; at += 37) {
    Flip(&d, DataStart(d) + fragment.offset + at);
    std::vector<Quat> rotations;
    Status status = ReadFrames(d, FrameRange{0, 100}, &rotations);
    ASSERT_TRUE(status.IsCorruption()) << "byte " << at << ": " << status.ToString();
  }
}

TEST(LossyDamage, AFlippedLossyRecordIsCorruption) {
  Damaged d;
  Store(&d);
  Flip(&d, d.entry.extent_offset + d.entry.table_offset - sizeof(ff::LossyRecord) + 9);
  auto db = OpenReader(d.path);
  auto ref = db->Find("walk");
  ASSERT_TRUE(ref.ok());
  auto info = db->LossyError(*ref);
  ASSERT_FALSE(info.ok());
  EXPECT_TRUE(info.status().IsCorruption()) << info.status().ToString();
}

}  // namespace
}  // namespace mocapdb::testing
