// The "done when": every layout returns exactly the numbers of the BVH
// reader, for every frame and joint of every shared BVH file.
#include <gtest/gtest.h>

#include "mocapdb/bvh_reader.h"
#include "mocapdb/database.h"
#include "tests/support/database_test_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

TEST(SharedData, EveryLayoutReturnsTheBvhReaderNumbersForEveryFile) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  std::vector<std::pair<std::string, Motion>> motions;
  for (const auto& path : FilesUnder(data / "bvh", ".bvh")) {
    auto document = ReadBvhFile(path.string());
    ASSERT_TRUE(document.ok()) << document.status().ToString();
    motions.emplace_back(path.stem().string(), std::move(document->motion));
  }
  ASSERT_GE(motions.size(), 60u);
  TempDir dir;
  for (const Layout& layout : AllLayouts()) {
    std::filesystem::path path = dir / "db.mocap";
    std::filesystem::remove(path);
    auto db = OpenWriter(path);
    for (const auto& [key, motion] : motions) ASSERT_TRUE(db->Put(key, motion, layout).ok()) << key;
    ASSERT_TRUE(db->Commit().ok());
    auto reader = OpenReader(path);
    for (const auto& [key, motion] : motions) {
      auto ref = reader->Find(key);
      ASSERT_TRUE(ref.ok()) << key;
      auto read = reader->ReadMotion(*ref, FrameRange{0, ref->frame_count()});
      ASSERT_TRUE(read.ok()) << read.status().ToString();
      SCOPED_TRACE(key + " in " + LayoutName(layout));
      ExpectSameFrames(motion, FrameRange{0, motion.frame_count}, *read);
      if (layout.compression == Compression::kNone && motion.frame_count > 0) {
        uint32_t joint = ref->joint_count() / 2;
        auto view = reader->Rotations(*ref, joint, FrameRange{0, ref->frame_count()});
        ASSERT_TRUE(view.ok());
        for (uint32_t f = 0; f < view->size(); ++f) {
          ASSERT_TRUE(SameBits((*view)[f], motion.rotation(f, joint)));
        }
      }
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
}

}  // namespace
}  // namespace mocapdb::testing
