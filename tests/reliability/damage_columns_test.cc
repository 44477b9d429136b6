// A damaged column descriptor is refused by every read that uses its column,
// verifying or not (spec/format.md 6.3, "for each column used"), with a
// Corruption naming the file, the descriptor's offset, the motion and the
// column; the output is poisoned, and the motion's other columns stay
// readable. A Get checks each column straight into its plan slot
// (engine/read_plan.cc); these cases pin every refusal of that check.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "format/file_format.h"
#include "mocapdb/database.h"
#include "tests/support/database_test_support.h"
#include "tests/support/reliability_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

namespace ff = file_format;

constexpr uint32_t kFixtureFrames = 40;
constexpr uint32_t kDamagedColumn = 2;

// One uncompressed motion in frame blocks of 8 (B = 5, so a block stride
// enters the bounds), with no constant column.
struct ColumnFixture {
  std::filesystem::path path;
  std::string bytes;
  Motion motion;
  uint64_t descriptor_offset = 0;  // of column kDamagedColumn
};

ColumnFixture MakeColumnFixture(const TempDir& dir) {
  ColumnFixture fixture;
  fixture.path = dir / "db.mocap";
  fixture.motion = RandomMotion(7, RandomMotionOptions{4, 4, kFixtureFrames, kFixtureFrames, 0.0});
  auto db = OpenWriter(fixture.path);
  EXPECT_TRUE(db->Put("a", fixture.motion, MakeLayout("frame:8")).ok());
  EXPECT_TRUE(db->Commit().ok());
  db.reset();
  fixture.bytes = ReadFileOrDie(fixture.path);
  for (const FileRegion& region : MapRegions(fixture.path)) {
    if (region.what == "extent of a") {
      // The column table opens the extent (spec 3.4).
      fixture.descriptor_offset = region.begin + kDamagedColumn * sizeof(ff::ColumnDesc);
    }
  }
  EXPECT_GT(fixture.descriptor_offset, 0u);
  return fixture;
}

struct Damage {
  const char* name;
  const char* reason;  // as the message gives it
  void (*apply)(ff::ColumnDesc* desc);
};

const Damage kDamages[] = {
    {"misaligned", "misaligned offset", [](ff::ColumnDesc* d) { d->offset += 4; }},
    {"ordinal", "varying ordinal out of range", [](ff::ColumnDesc* d) { d->ordinal = 1000; }},
    {"offset past the data", "chunks outside the data region",
     [](ff::ColumnDesc* d) { d->offset = uint64_t{1} << 40; }},
    {"stride past the data", "chunks outside the data region",
     [](ff::ColumnDesc* d) { d->block_stride16 = 0xFFFFFFFFu; }},
    // (B - 1) * stride + offset wraps around 2^64: the bounds must not.
    {"wrapping offset", "chunks outside the data region",
     [](ff::ColumnDesc* d) { d->offset = ~uint64_t{0} - 15; }},
    {"constant outside its region", "constant outside the constants region",
     [](ff::ColumnDesc* d) {
       d->ordinal = ff::kConstantColumnBit;
       d->offset = 16 * 1024;  // the motion has no constants: its region is empty
     }},
};

TEST(DamagedColumn, EveryRefusalIsACorruptionNamingTheDescriptorAndTheColumn) {
  TempDir dir;
  const ColumnFixture fixture = MakeColumnFixture(dir);
  ASSERT_GT(fixture.descriptor_offset, 0u);
  for (const Damage& damage : kDamages) {
    SCOPED_TRACE(damage.name);
    std::string bytes = fixture.bytes;
    ff::ColumnDesc desc;
    std::memcpy(&desc, bytes.data() + fixture.descriptor_offset, sizeof(desc));
    damage.apply(&desc);
    std::memcpy(bytes.data() + fixture.descriptor_offset, &desc, sizeof(desc));
    WriteFileOrDie(fixture.path, bytes);

    auto db = OpenReader(fixture.path);
    auto ref = db->Find("a");
    ASSERT_TRUE(ref.ok()) << ref.status().ToString();
    const std::string where = fixture.path.string() + ": offset " +
                              std::to_string(fixture.descriptor_offset) + " (motion 'a', column " +
                              std::to_string(kDamagedColumn) + "): " + damage.reason;
    // A view checks the one column it points into the same way.
    auto view = db->Rotations(*ref, kDamagedColumn, FrameRange{0, kFixtureFrames});
    ASSERT_FALSE(view.ok());
    EXPECT_TRUE(view.status().IsCorruption());
    EXPECT_EQ(view.status().message(), where);
    for (bool verify : {false, true}) {
      SCOPED_TRACE(verify ? "verifying" : "not verifying");
      for (PoseOrder order : {PoseOrder::kFrameMajor, PoseOrder::kJointMajor}) {
        std::vector<Quat> rotations(8 * 4);
        GetRequest request;
        request.frames = FrameRange{16, 24};
        request.order = order;
        request.verify_checksums = verify;
        Status status = db->Get(*ref, request, PoseBuffer{rotations, {}, {}});
        ASSERT_TRUE(status.IsCorruption()) << status.ToString();
        if (verify) {
          // The header region's checksum covers the column table: it is
          // checked first, and names the motion's header.
          EXPECT_NE(status.message().find("header"), std::string_view::npos) << status.ToString();
        } else {
          EXPECT_EQ(status.message(), where);
        }
        EXPECT_TRUE(std::isnan(rotations[0].w) && std::isnan(rotations.back().w))
            << "a refused get leaves no numbers behind";
      }
    }
    // The motion's other columns read exactly, without the damaged one.
    const std::vector<uint32_t> others = {0, 1, 3};
    std::vector<Quat> rotations(kFixtureFrames * others.size());
    GetRequest request;
    request.frames = FrameRange{0, kFixtureFrames};
    request.joints = others;
    request.verify_checksums = false;
    ASSERT_TRUE(db->Get(*ref, request, PoseBuffer{rotations, {}, {}}).ok());
    for (uint32_t f = 0; f < kFixtureFrames; ++f) {
      for (size_t j = 0; j < others.size(); ++j) {
        EXPECT_TRUE(
            SameBits(rotations[f * others.size() + j], fixture.motion.rotation(f, others[j])))
            << "frame " << f << " joint " << others[j];
      }
    }
  }
}

}  // namespace
}  // namespace mocapdb::testing
