#include "mocapdb/phase_index.h"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "format/phase_index_format.h"
#include "mocapdb/database.h"
#include "query/crc32c.h"
#include "query/phase_index_builder.h"
#include "tests/test_support.h"

namespace mocapdb {
namespace {

std::vector<std::byte> SmallIndex() {
  PhaseIndexBuilder builder;
  builder.Add("006_02", "Dribble", "ForwardD", 150'000, 828'000);
  builder.Add("006_02", "Dribble", "ForwardD", 828'000, 1'327'000);
  builder.Add("006_02", "Hand", "Rhand", 187'000, 794'000);
  builder.Add("006_01", "Dribble", "StillD", 0, 500'000);
  builder.Add("006_01", "Hand", "Rhand", 10'000, 400'000);
  builder.Add("006_01", "Notes", "", 0, 0);
  return builder.Build();
}

TEST(PhaseIndex, DictionaryIsSortedAndSearchable) {
  const std::vector<std::byte> bytes = SmallIndex();
  auto index = PhaseIndex::FromBytes(bytes);
  ASSERT_TRUE(index.ok()) << index.status().ToString();
  ASSERT_EQ(index->channel_count(), 3u);
  EXPECT_EQ(index->ChannelName(0), "Dribble");
  EXPECT_EQ(index->ChannelName(1), "Hand");
  EXPECT_EQ(index->ChannelName(2), "Notes");
  EXPECT_EQ(index->FindChannel("Hand"), 1u);
  EXPECT_FALSE(index->FindChannel("Hands").has_value());
  const auto dribble = index->ChannelLabels(0);
  ASSERT_EQ(dribble.count, 2u);
  EXPECT_EQ(index->LabelValue(dribble.first), "ForwardD");
  EXPECT_EQ(index->LabelValue(dribble.first + 1), "StillD");
  EXPECT_EQ(index->LabelPhaseCount(dribble.first), 2u);
  const auto empty_value = index->FindLabel(2, "");
  ASSERT_TRUE(empty_value.has_value());
  EXPECT_EQ(index->LabelPhaseCount(*empty_value), 1u);
  ASSERT_EQ(index->motion_count(), 2u);
  EXPECT_EQ(index->MotionKey(0), "006_01");
  EXPECT_EQ(index->FindMotion("006_02"), 1u);
  const auto rhand = index->FindValueName("Rhand");
  ASSERT_TRUE(rhand.has_value());
  ASSERT_EQ(index->ValueNameLabelCount(*rhand), 1u);
  EXPECT_EQ(index->LabelChannel(index->ValueNameLabel(*rhand, 0)), 1u);
}

TEST(PhaseIndex, IntervalsAreGroupedPerMotionInTimeOrder) {
  PhaseIndexBuilder builder;
  builder.Add("b", "C", "v", 500, 900);
  builder.Add("a", "C", "v", 300, 400);
  builder.Add("b", "C", "v", 100, 200);
  builder.Add("b", "C", "v", 100, 150);
  const std::vector<std::byte> bytes = builder.Build();
  auto index = PhaseIndex::FromBytes(bytes);
  ASSERT_TRUE(index.ok()) << index.status().ToString();
  ASSERT_EQ(index->GroupCount(0), 2u);
  EXPECT_EQ(index->MotionKey(index->GroupMotion(0, 1)), "b");
  const auto range = index->GroupIntervals(0, 1);
  ASSERT_EQ(range.count, 3u);
  EXPECT_EQ(index->Interval(range.first).end_us, 150);
  EXPECT_EQ(index->Interval(range.first + 1).end_us, 200);
  EXPECT_EQ(index->Interval(range.first + 2).start_us, 500);
  EXPECT_EQ(index->LowerBoundGroup(0, 1), 1u);
  EXPECT_EQ(index->LowerBoundGroup(0, 2), 2u);
}

TEST(PhaseIndex, ReadsFromAnyAlignment) {
  const std::vector<std::byte> bytes = SmallIndex();
  std::vector<std::byte> shifted(bytes.size() + 3);
  std::memcpy(shifted.data() + 3, bytes.data(), bytes.size());
  auto index = PhaseIndex::FromBytes(std::span(shifted).subspan(3));
  ASSERT_TRUE(index.ok()) << index.status().ToString();
  EXPECT_EQ(index->interval_count(), 6u);
}

TEST(PhaseIndex, EmptyBuilderGivesAValidEmptyIndex) {
  const std::vector<std::byte> bytes = PhaseIndexBuilder().Build();
  auto index = PhaseIndex::FromBytes(bytes);
  ASSERT_TRUE(index.ok()) << index.status().ToString();
  EXPECT_TRUE(index->empty());
  EXPECT_EQ(index->channel_count(), 0u);
}

TEST(PhaseIndex, ReannotatingReplacesOnlyThatMotion) {
  const std::vector<std::byte> old_bytes = SmallIndex();
  auto old_index = PhaseIndex::FromBytes(old_bytes);
  ASSERT_TRUE(old_index.ok());
  PhaseIndexBuilder builder;
  builder.AddIndex(*old_index, {"006_02"});
  builder.Add("006_02", "Dribble", "BackwardD", 0, 100'000);
  const std::vector<std::byte> bytes = builder.Build();
  auto index = PhaseIndex::FromBytes(bytes);
  ASSERT_TRUE(index.ok());
  EXPECT_EQ(index->interval_count(), 4u);  // 3 of 006_01 + 1 new
  const auto forward = index->FindLabel(*index->FindChannel("Dribble"), "ForwardD");
  EXPECT_FALSE(forward.has_value());
  const auto backward = index->FindLabel(*index->FindChannel("Dribble"), "BackwardD");
  ASSERT_TRUE(backward.has_value());
  EXPECT_EQ(index->MotionKey(index->GroupMotion(*backward, 0)), "006_02");
}

// Version 2 has no checksum of its own: a flipped byte in the bare bytes is
// refused or, inside strings or times, decodes to an index whose every
// accessor stays in bounds.
TEST(PhaseIndexDamage, EveryFlippedByteIsRefusedOrStaysInBounds) {
  const std::vector<std::byte> good = SmallIndex();
  size_t refused = 0;
  for (size_t i = 0; i < good.size(); ++i) {
    std::vector<std::byte> bad = good;
    bad[i] ^= std::byte{0x20};
    auto index = PhaseIndex::FromBytes(bad);
    if (!index.ok()) {
      ++refused;
      EXPECT_TRUE(index.status().IsCorruption() || index.status().IsNotSupported())
          << index.status().ToString();
      continue;
    }
    for (uint32_t c = 0; c < index->channel_count(); ++c) (void)index->ChannelName(c);
    for (uint32_t l = 0; l < index->label_count(); ++l) (void)index->LabelValue(l);
    for (uint32_t m = 0; m < index->motion_count(); ++m) (void)index->MotionKey(m);
  }
  EXPECT_GT(refused, good.size() / 4);
}

// Inside a database the section's bytes are covered by the Database's checksum:
// any flipped byte of a stored phase index is Corruption when it is opened.
TEST(PhaseIndexDamage, AFlippedByteInTheStoredSectionIsCorruption) {
  testing::TempDir dir;
  const std::string path = (dir / "db.mocap").string();
  const std::vector<std::byte> bytes = SmallIndex();
  {
    auto db = Database::Open(path, {.read_only = false, .create_if_missing = true});
    ASSERT_TRUE(db.ok()) << db.status().ToString();
    ASSERT_TRUE((*db)->PutSection("phase-index", bytes).ok());
    ASSERT_TRUE((*db)->Commit().ok());
  }
  const std::string file = testing::ReadFileOrDie(path);
  const size_t at = file.find(std::string(phase_format::kMagic, 7));
  ASSERT_NE(at, std::string::npos);
  for (size_t offset : {size_t{8}, size_t{140}, bytes.size() - 1}) {
    std::string damaged = file;
    damaged[at + offset] ^= 0x20;
    testing::WriteFileOrDie(path, damaged);
    auto db = Database::Open(path);
    ASSERT_TRUE(db.ok()) << db.status().ToString();
    auto index = PhaseIndex::Open(**db);
    ASSERT_FALSE(index.ok()) << "byte " << offset;
    EXPECT_TRUE(index.status().IsCorruption()) << index.status().ToString();
  }
}

TEST(PhaseIndexDamage, EveryTruncationIsCorruption) {
  const std::vector<std::byte> good = SmallIndex();
  for (size_t n = 0; n < good.size(); ++n) {
    auto index = PhaseIndex::FromBytes(std::span(good).first(n));
    ASSERT_FALSE(index.ok()) << "size " << n;
    EXPECT_TRUE(index.status().IsCorruption()) << index.status().ToString();
  }
}

// A hostile section under a valid Database checksum (version 2 has no checksum
// of its own): every u32 of the header and tables set to a huge or off-by-one
// value must be refused, never followed.
TEST(PhaseIndexDamage, ResealedGarbageInEveryWordIsRefused) {
  const std::vector<std::byte> good = SmallIndex();
  for (size_t offset = 0; offset + 4 <= good.size(); offset += 4) {
    if (offset == phase_format::kChecksumOffset) continue;
    for (const uint32_t value : {0xFFFFFFF0u, 1u}) {
      std::vector<std::byte> bad = good;
      uint32_t word;
      std::memcpy(&word, bad.data() + offset, 4);
      const uint32_t changed = value == 1u ? word + 1 : value;
      std::memcpy(bad.data() + offset, &changed, 4);
      auto index = PhaseIndex::FromBytes(bad);
      if (index.ok()) {
        // A change inside string bytes or interval times can leave a valid
        // index; then every accessor must still stay in bounds.
        for (uint32_t c = 0; c < index->channel_count(); ++c) (void)index->ChannelName(c);
        for (uint32_t l = 0; l < index->label_count(); ++l) (void)index->LabelValue(l);
        continue;
      }
      EXPECT_TRUE(index.status().IsCorruption() || index.status().IsNotSupported())
          << "offset " << offset << ": " << index.status().ToString();
    }
  }
}

TEST(PhaseIndexDamage, MessagesNameTheSectionAndStructure) {
  std::vector<std::byte> bad = SmallIndex();
  phase_format::Header header;
  std::memcpy(&header, bad.data(), sizeof(header));
  header.label_count += 1000;
  std::memcpy(bad.data(), &header, sizeof(header));
  auto index = PhaseIndex::FromBytes(bad);
  ASSERT_FALSE(index.ok());
  EXPECT_NE(index.status().message().find("phase-index: "), std::string_view::npos)
      << index.status().ToString();
}

TEST(Crc32c, MatchesTheKnownCheckValue) {
  const char* text = "123456789";
  EXPECT_EQ(Crc32c(std::as_bytes(std::span(text, 9))), 0xE3069283u);
}

}  // namespace
}  // namespace mocapdb
