// The motion geometry's block arithmetic (engine/motion_geometry.h, spec/format.md 3.7-3.8)
// against the rules written out here: the fragment count of layout.h's table, and the
// blocks and checksum units a read of any frame range visits.
#include "engine/motion_geometry.h"

#include <gtest/gtest.h>

#include <vector>

namespace mocapdb::internal {
namespace {

uint64_t CeilDiv(uint64_t a, uint64_t b) { return (a + b - 1) / b; }

TEST(MotionGeometry, FragmentCountIsTheTableOfLayoutH) {
  for (uint32_t frames : {0u, 1u, 9u, 10u, 11u, 4000u}) {
    for (uint32_t joints : {1u, 31u}) {
      for (uint32_t p : {1u, 10u, 100u, 5000u}) {
        const uint64_t blocks = CeilDiv(frames, p);
        EXPECT_EQ(FragmentCount({AccessMode::kFullAccess}, frames, joints), 1u);
        EXPECT_EQ(FragmentCount({AccessMode::kByFrame, p}, frames, joints), blocks);
        EXPECT_EQ(FragmentCount({AccessMode::kByJoint}, frames, joints), joints);
        EXPECT_EQ(FragmentCount({AccessMode::kByJointAndFrame, p}, frames, joints), joints * blocks)
            << frames << " frames, " << joints << " joints, p " << p;
      }
    }
  }
}

TEST(MotionGeometry, LocateFrameIsTheBlockAndTheFrameInIt) {
  for (uint32_t p : {1u, 7u, 256u}) {
    for (uint32_t frame = 0; frame < 1000; ++frame) {
      const FrameInBlock place = LocateFrame(frame, p);
      ASSERT_LT(place.offset, p);
      ASSERT_EQ(FirstFrameOfBlock(place.block, p) + place.offset, frame);
    }
  }
}

// Every asked frame is visited once, by the block that holds it, inside a
// checksum unit the read hashes; no other frame is asked.
TEST(MotionGeometry, ABlockWalkAsksEveryFrameOfTheRangeOnce) {
  for (uint32_t n : {1u, 5u, 64u, 300u, 1000u}) {
    for (uint32_t p : {1u, 3u, 10u, 256u, 1000u}) {
      if (p > n) continue;
      for (const ChecksumUnits& units :
           {ChecksumUnitsOf(0, p), ChecksumUnitsOf(file_format::kFlagChecksumStripes, p)}) {
        for (uint32_t begin = 0; begin < n; begin += 1 + n / 7) {
          for (uint32_t end = begin + 1; end <= n; end += 1 + n / 5) {
            std::vector<int> asked(n, 0);
            const BlockRange blocks = BlocksHolding({begin, end}, p);
            for (uint32_t block = blocks.first; block <= blocks.last; ++block) {
              const BlockSpan span = BlockSpanOf(n, p, block, begin, end);
              ASSERT_LT(span.copy_lo, span.copy_hi);
              ASSERT_LE(span.copy_hi, span.valid);
              const UnitRange held = UnitsHolding(units, span);
              const uint32_t lo = ChecksumUnitFrames(units, held.first, span.valid).lo;
              const uint32_t hi = ChecksumUnitFrames(units, held.last, span.valid).hi;
              ASSERT_LE(lo, span.copy_lo);
              ASSERT_GE(hi, span.copy_hi);
              for (uint32_t f = span.copy_lo; f < span.copy_hi; ++f) ++asked[span.first + f];
            }
            for (uint32_t f = 0; f < n; ++f) {
              ASSERT_EQ(asked[f], f >= begin && f < end ? 1 : 0)
                  << "frame " << f << " of [" << begin << ", " << end << "), P " << p;
            }
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace mocapdb::internal
