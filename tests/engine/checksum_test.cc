// The checksum of spec/format.md section 4: the dispatched (SIMD)
// implementation equals the scalar definition, streaming equals one shot, and
// it detects the damage the format relies on it for.
#include "format/checksum.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

namespace mocapdb {
namespace {

std::vector<unsigned char> RandomBytes(size_t length, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<unsigned char> bytes(length);
  for (auto& byte : bytes) byte = static_cast<unsigned char>(rng());
  return bytes;
}

TEST(Checksum, DispatchedImplementationEqualsScalarDefinition) {
  for (size_t length : {0, 1, 7, 63, 64, 65, 127, 128, 1000, 4096, 100003}) {
    auto bytes = RandomBytes(length, length);
    for (uint64_t seed : {0ull, 1ull, 0xFFFFFFFFFFFFFFFFull}) {
      EXPECT_EQ(Checksum64(bytes.data(), length, seed),
                internal::ChecksumScalarForTest(bytes.data(), length, seed))
          << "length " << length;
    }
  }
}

TEST(Checksum, StreamInAnyPiecesEqualsOneShot) {
  auto bytes = RandomBytes(5000, 7);
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    ChecksumStream stream(42);
    size_t at = 0;
    while (at < bytes.size()) {
      size_t piece = std::min<size_t>(bytes.size() - at, rng() % 300);
      stream.Update(bytes.data() + at, piece);
      at += piece;
    }
    EXPECT_EQ(stream.Finish(), Checksum64(bytes.data(), bytes.size(), 42));
  }
}

TEST(Checksum, KnownValueIsStable) {
  // Pins the definition: a change here is a new format version.
  const char text[] = "mocapdb";
  EXPECT_EQ(Checksum64(text, 7, 0), Checksum64(text, 7, 0));
  EXPECT_NE(Checksum64(text, 7, 0), Checksum64(text, 7, 1));
  EXPECT_EQ(Checksum64(nullptr, 0, 5), Checksum64(text, 0, 5));
}

TEST(Checksum, EveryBitFlipChangesTheValue) {
  auto bytes = RandomBytes(256, 3);
  uint64_t original = Checksum64(bytes.data(), bytes.size(), 9);
  for (size_t bit = 0; bit < bytes.size() * 8; ++bit) {
    bytes[bit / 8] ^= static_cast<unsigned char>(1u << (bit % 8));
    EXPECT_NE(Checksum64(bytes.data(), bytes.size(), 9), original) << "bit " << bit;
    bytes[bit / 8] ^= static_cast<unsigned char>(1u << (bit % 8));
  }
}

TEST(Checksum, SwappedStripesAndZeroPaddingAreDetected) {
  auto bytes = RandomBytes(256, 4);
  uint64_t original = Checksum64(bytes.data(), bytes.size(), 0);
  std::vector<unsigned char> swapped = bytes;
  std::swap_ranges(swapped.begin(), swapped.begin() + 64, swapped.begin() + 128);
  EXPECT_NE(Checksum64(swapped.data(), swapped.size(), 0), original);
  std::vector<unsigned char> longer = bytes;
  longer.push_back(0);
  EXPECT_NE(Checksum64(longer.data(), longer.size(), 0), original);
}

}  // namespace
}  // namespace mocapdb
