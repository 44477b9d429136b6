// The bytes of a phase index written by each format version, kept forever:
// every later reader must decode them to the same dictionary and intervals, and
// the builder must keep producing the latest version's bytes.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "mocapdb/phase_index.h"
#include "mocapdb/phase_query.h"
#include "query/phase_index_builder.h"

namespace mocapdb {
namespace {

// Phases: 006_02 Dribble=ForwardD 150-828 ms, 006_02 Hand=Rhand 187-794 ms,
// 006_01 Dribble=StillD 0-500 ms, 006_01 Notes="" at 250 ms (a point).
const char kVersion1Hex[] =
    "4d44425048495800010000008800000048020000000000000300000004000000"
    "0400000002000000040000000000000004000000000000008800000000000000"
    "2f00000000000000b800000000000000e8000000000000006801000000000000"
    "a801000000000000b801000000000000c8010000000000000802000000000000"
    "f2bb05980000000044726962626c65466f7277617264445374696c6c4448616e"
    "645268616e644e6f7465733030365f30313030365f3032000000000007000000"
    "0000000002000000150000000400000002000000010000001e00000005000000"
    "0300000001000000070000000800000000000000010000000000000001000000"
    "01000000000000000f0000000600000000000000030000000100000001000000"
    "0100000000000000190000000500000001000000020000000200000001000000"
    "0100000000000000230000000000000002000000000000000300000001000000"
    "0100000000000000230000000000000000000000010000000700000008000000"
    "0100000001000000190000000500000002000000010000000f00000006000000"
    "0300000001000000030000000000000002000000010000002300000006000000"
    "2900000006000000010000000100000000000000000000000000000001000000"
    "0100000000000000010000000100000002000000000000000000000001000000"
    "0300000000000000f04902000000000060a20c00000000000000000000000000"
    "20a107000000000078da020000000000901d0c000000000090d0030000000000"
    "90d0030000000000";

// The same phases written by version 2: version 1's bytes with version = 2 and
// the checksum field 0 (the Database's checksum is the only one).
const char kVersion2Hex[] =
    "4d44425048495800020000008800000048020000000000000300000004000000"
    "0400000002000000040000000000000004000000000000008800000000000000"
    "2f00000000000000b800000000000000e8000000000000006801000000000000"
    "a801000000000000b801000000000000c8010000000000000802000000000000"
    "000000000000000044726962626c65466f7277617264445374696c6c4448616e"
    "645268616e644e6f7465733030365f30313030365f3032000000000007000000"
    "0000000002000000150000000400000002000000010000001e00000005000000"
    "0300000001000000070000000800000000000000010000000000000001000000"
    "01000000000000000f0000000600000000000000030000000100000001000000"
    "0100000000000000190000000500000001000000020000000200000001000000"
    "0100000000000000230000000000000002000000000000000300000001000000"
    "0100000000000000230000000000000000000000010000000700000008000000"
    "0100000001000000190000000500000002000000010000000f00000006000000"
    "0300000001000000030000000000000002000000010000002300000006000000"
    "2900000006000000010000000100000000000000000000000000000001000000"
    "0100000000000000010000000100000002000000000000000000000001000000"
    "0300000000000000f04902000000000060a20c00000000000000000000000000"
    "20a107000000000078da020000000000901d0c000000000090d0030000000000"
    "90d0030000000000";

std::vector<std::byte> FromHex(const std::string& hex) {
  std::vector<std::byte> bytes;
  for (size_t i = 0; i + 1 < hex.size(); i += 2) {
    bytes.push_back(static_cast<std::byte>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  }
  return bytes;
}

void ExpectTheGoldenPhases(const std::vector<std::byte>& bytes) {
  ASSERT_EQ(bytes.size(), 584u);
  auto index = PhaseIndex::FromBytes(bytes);
  ASSERT_TRUE(index.ok()) << index.status().ToString();
  ASSERT_EQ(index->channel_count(), 3u);
  EXPECT_EQ(index->ChannelName(2), "Notes");
  ASSERT_EQ(index->motion_count(), 2u);
  EXPECT_EQ(index->MotionKey(1), "006_02");
  auto hits = Evaluate(
      *index, PhaseQuery::Phase("Dribble", "ForwardD").And(PhaseQuery::Phase("Hand", "Rhand")));
  ASSERT_TRUE(hits.ok());
  ASSERT_EQ(hits->size(), 1u);
  EXPECT_EQ((*hits)[0].start_ms, 187);
  EXPECT_EQ((*hits)[0].end_ms, 794);
  auto point = Evaluate(*index, PhaseQuery::Phase("Notes", "").And(PhaseQuery::Value("StillD")));
  ASSERT_TRUE(point.ok());
  ASSERT_EQ(point->size(), 1u);
  EXPECT_EQ((*point)[0].start_ms, 250);
}

TEST(PhaseIndexGolden, Version1BytesDecodeForever) { ExpectTheGoldenPhases(FromHex(kVersion1Hex)); }

TEST(PhaseIndexGolden, Version2BytesDecodeForever) { ExpectTheGoldenPhases(FromHex(kVersion2Hex)); }

TEST(PhaseIndexGolden, Version1ChecksumIsStillVerified) {
  std::vector<std::byte> bytes = FromHex(kVersion1Hex);
  bytes[140] ^= std::byte{0x01};  // inside the string table: structurally still valid
  auto index = PhaseIndex::FromBytes(bytes);
  ASSERT_FALSE(index.ok());
  EXPECT_NE(index.status().message().find("checksum mismatch"), std::string_view::npos)
      << index.status().ToString();
}

TEST(PhaseIndexGolden, Version2RefusesANonZeroChecksumField) {
  std::vector<std::byte> bytes = FromHex(kVersion2Hex);
  bytes[128] = std::byte{0x01};
  EXPECT_TRUE(PhaseIndex::FromBytes(bytes).status().IsCorruption());
}

TEST(PhaseIndexGolden, BuilderWritesTheVersion2Bytes) {
  PhaseIndexBuilder builder;
  builder.Add("006_02", "Dribble", "ForwardD", 150000, 828000);
  builder.Add("006_02", "Hand", "Rhand", 187000, 794000);
  builder.Add("006_01", "Dribble", "StillD", 0, 500000);
  builder.Add("006_01", "Notes", "", 250000, 250000);
  EXPECT_EQ(builder.Build(), FromHex(kVersion2Hex));
}

}  // namespace
}  // namespace mocapdb
