// The checksum of spec/format.md section 4: the dispatched (SIMD)
// implementation equals the scalar definition, streaming equals one shot, and
// it detects the damage the format relies on it for.
#include "format/checksum.h"

#include <gtest/gtest.h>
#include <sys/mman.h>
#include <unistd.h>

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

// Inputs of up to one stripe take a path of their own (keys, on every Find).
TEST(Checksum, EveryShortLengthEqualsScalarDefinition) {
  for (size_t length = 0; length <= 130; ++length) {
    auto bytes = RandomBytes(length, 1000 + length);
    for (uint64_t seed : {0ull, 3ull, 0x8000000000000000ull}) {
      EXPECT_EQ(Checksum64(bytes.data(), length, seed),
                internal::ChecksumScalarForTest(bytes.data(), length, seed))
          << "length " << length;
    }
  }
}

// The one-stripe path reads its input in place, the last partial word by
// overlapping loads: it must not touch a byte past the input. Each input here
// ends where an unreadable page begins, so a read past it faults.
TEST(Checksum, ShortInputsEndingAtAnUnreadablePageReadNothingPastThem) {
  const size_t page = static_cast<size_t>(::sysconf(_SC_PAGESIZE));
  void* mapped =
      ::mmap(nullptr, 2 * page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(mapped, MAP_FAILED);
  auto* bytes = static_cast<unsigned char*>(mapped);
  ASSERT_EQ(::mprotect(bytes + page, page, PROT_NONE), 0);
  for (size_t length = 1; length <= 64; ++length) {
    unsigned char* input = bytes + page - length;
    auto random = RandomBytes(length, 2000 + length);
    std::memcpy(input, random.data(), length);
    EXPECT_EQ(Checksum64(input, length, 5), internal::ChecksumScalarForTest(input, length, 5))
        << "length " << length;
  }
  ::munmap(mapped, 2 * page);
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

TEST(Checksum, KnownValuesArePinned) {
  // The definition of spec/format.md 4.1: a change here is a new format version.
  const char text[] = "mocapdb";
  EXPECT_EQ(Checksum64(text, 7, 0), 0x3A687799DB813B94ull);
  std::vector<unsigned char> bytes(1000);
  for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<unsigned char>(i * 7);
  EXPECT_EQ(Checksum64(bytes.data(), bytes.size(), 3), 0x83FCCAFEA768583Dull);
  EXPECT_EQ(Checksum64(nullptr, 0, 0), 0xE76EBE3D562563D5ull);
  EXPECT_NE(Checksum64(text, 7, 0), Checksum64(text, 7, 1));
}

TEST(Checksum, FusedCopyAndScatterHashAndMoveTheSameBytes) {
  auto bytes = RandomBytes(16 * 300, 12);
  uint64_t expected = Checksum64(bytes.data(), bytes.size(), 8);
  std::vector<unsigned char> copy(bytes.size());
  ChecksumStream stream(8);
  stream.UpdateAndCopy(bytes.data(), 1000, copy.data());
  stream.UpdateAndCopy(bytes.data() + 1000, bytes.size() - 1000, copy.data() + 1000);
  EXPECT_EQ(stream.Finish(), expected);
  EXPECT_EQ(copy, bytes);
  constexpr size_t kStride = 48;
  std::vector<unsigned char> rows(300 * kStride, 0xEE);
  ChecksumStream scatter(8);
  scatter.UpdateAndScatter16(bytes.data(), 16 * 100, rows.data(), kStride);
  scatter.UpdateAndScatter16(bytes.data() + 16 * 100, 16 * 200, rows.data() + 100 * kStride,
                             kStride);
  EXPECT_EQ(scatter.Finish(), expected);
  for (size_t i = 0; i < 300; ++i) {
    ASSERT_EQ(std::memcmp(rows.data() + i * kStride, bytes.data() + i * 16, 16), 0) << i;
    ASSERT_EQ(rows[i * kStride + 16], 0xEE) << "only the element is written";
  }
}

TEST(Checksum, FusedPairHashesBothColumnsAndInterleavesThem) {
  // 300 elements in pieces of 100 (whole stripes) and 1 + 199 (a partial
  // stripe left over, which must fall back without losing bytes).
  auto a = RandomBytes(16 * 300, 21);
  auto b = RandomBytes(16 * 300, 22);
  for (size_t first : {size_t{100}, size_t{1}}) {
    constexpr size_t kStride = 80;
    std::vector<unsigned char> rows(300 * kStride, 0xEE);
    ChecksumStream sa(6), sb(7);
    sa.UpdatePairAndInterleave16(sb, a.data(), b.data(), 16 * first, rows.data(), kStride);
    sa.UpdatePairAndInterleave16(sb, a.data() + 16 * first, b.data() + 16 * first,
                                 16 * (300 - first), rows.data() + first * kStride, kStride);
    EXPECT_EQ(sa.Finish(), Checksum64(a.data(), a.size(), 6)) << first;
    EXPECT_EQ(sb.Finish(), Checksum64(b.data(), b.size(), 7)) << first;
    for (size_t i = 0; i < 300; ++i) {
      ASSERT_EQ(std::memcmp(rows.data() + i * kStride, a.data() + i * 16, 16), 0) << i;
      ASSERT_EQ(std::memcmp(rows.data() + i * kStride + 16, b.data() + i * 16, 16), 0) << i;
      ASSERT_EQ(rows[i * kStride + 32], 0xEE) << "only the two elements are written";
    }
  }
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
