#include "engine/row_scatter.h"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

namespace mocapdb::internal {
namespace {

// Elements are numbered 16-byte blocks; every byte of element k is k's low byte
// mixed with its position, so a misplaced or half-copied element shows.
std::vector<std::byte> Column(uint32_t count, uint32_t tag) {
  std::vector<std::byte> column(size_t{count} * 16);
  for (size_t i = 0; i < column.size(); ++i) column[i] = std::byte((i * 7 + tag * 31) & 0xFF);
  return column;
}

TEST(RowScatter, PairPutsBothColumnsSideBySideInEveryRow) {
  for (uint32_t count : {0u, 1u, 2u, 3u, 7u, 16u, 33u}) {
    for (size_t stride : {size_t{32}, size_t{48}, size_t{608}}) {
      std::vector<std::byte> a = Column(count, 1), b = Column(count, 2);
      std::vector<std::byte> out(size_t{count} * stride + 16, std::byte{0xEE});
      ScatterColumnPair16(a.data(), b.data(), count, out.data(), stride);
      for (uint32_t i = 0; i < count; ++i) {
        EXPECT_EQ(std::memcmp(out.data() + i * stride, a.data() + i * 16, 16), 0)
            << count << " " << i;
        EXPECT_EQ(std::memcmp(out.data() + i * stride + 16, b.data() + i * 16, 16), 0)
            << count << " " << i;
        for (size_t k = 32; k < stride && i + 1 < count; ++k) {
          ASSERT_EQ(out[i * stride + k], std::byte{0xEE}) << "wrote between rows";
        }
      }
    }
  }
}

}  // namespace
}  // namespace mocapdb::internal
