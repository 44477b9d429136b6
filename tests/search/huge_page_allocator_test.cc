// HugePageAllocator (search/huge_page_allocator_internal.h): blocks of 2 MiB
// and more start on a 2 MiB boundary (where the kernel can back them with huge
// pages), smaller ones are ordinary, and a vector using it holds its values.
#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>

#include "search/huge_page_allocator_internal.h"

namespace mocapdb::internal {
namespace {

TEST(HugePageAllocator, LargeBlocksStartOnAHugePageBoundary) {
  HugePageAllocator<float> allocator;
  const size_t floats = (size_t{3} << 20) / sizeof(float);  // 3 MiB
  float* large = allocator.allocate(floats);
  EXPECT_EQ(reinterpret_cast<uintptr_t>(large) % HugePageAllocator<float>::kHugePage, 0u);
  large[0] = 1.0f;
  large[floats - 1] = 2.0f;  // the whole block is usable
  EXPECT_EQ(large[0] + large[floats - 1], 3.0f);
  allocator.deallocate(large, floats);

  float* small = allocator.allocate(100);
  ASSERT_NE(small, nullptr);
  small[99] = 4.0f;
  EXPECT_EQ(small[99], 4.0f);
  allocator.deallocate(small, 100);
}

TEST(HugePageAllocator, AVectorKeepsItsValuesAcrossGrowth) {
  IndexFloats values;
  for (int i = 0; i < 1 << 20; ++i) values.push_back(static_cast<float>(i));  // grows past 2 MiB
  EXPECT_EQ(reinterpret_cast<uintptr_t>(values.data()) % HugePageAllocator<float>::kHugePage, 0u);
  EXPECT_EQ(std::accumulate(values.begin(), values.begin() + 1000, 0.0), 499500.0);
  EXPECT_EQ(values.back(), static_cast<float>((1 << 20) - 1));
}

}  // namespace
}  // namespace mocapdb::internal
