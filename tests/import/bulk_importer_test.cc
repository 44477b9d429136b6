// ImportFiles, the library's bulk importer: what `mocapdb import` does, for a
// C++ caller (mocapdb/bulk_importer.h).
#include "mocapdb/bulk_importer.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/bvh_writer.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

namespace fs = std::filesystem;

std::unique_ptr<Database> Writer(const fs::path& path) {
  auto db = Database::Open(path.string(), {.read_only = false, .create_if_missing = true});
  EXPECT_TRUE(db.ok()) << db.status().ToString();
  return db.ok() ? std::move(*db) : nullptr;
}

TEST(BulkImporter, StoresEveryGoodFileWithItsWarningsAndReportsEachBadOne) {
  TempDir dir;
  fs::create_directories(dir / "tree/s1");
  for (int i = 0; i < 5; ++i) {
    const Motion motion = synth::GenerateMotion(synth::CmuLikeSkeleton(), 30 + i, 40 + i);
    ASSERT_TRUE(
        WriteBvhFile(motion, (dir / "tree/s1" / (std::to_string(i) + ".bvh")).string()).ok());
  }
  WriteFileOrDie(dir / "tree/short.bvh",
                 "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Zrotation Xrotation "
                 "Yrotation\n  End Site\n  {\n    OFFSET 0 1 0\n  }\n}\nMOTION\nFrames: 9\n"
                 "Frame Time: 0.01\n1 2 3\n");
  WriteFileOrDie(dir / "tree/broken.bvh", "HIERARCHY\nROOT\n");
  {  // sparse: refused from its size, before it is read
    std::ofstream(dir / "tree/huge.bvh").put('x');
    fs::resize_file(dir / "tree/huge.bvh", (uint64_t{4} << 30) + 1);
  }
  InputSet inputs = CollectInputFiles({(dir / "tree").string()}, kBvhExtensions, {});
  ASSERT_EQ(inputs.files.size(), 8u);
  std::vector<std::string> reported;
  for (unsigned jobs : {1u, 3u}) {
    auto db = Writer(dir / ("db" + std::to_string(jobs)));
    ASSERT_NE(db, nullptr);
    ImportOptions options;
    options.jobs = jobs;
    reported.clear();
    auto report = ImportFiles(
        db.get(), inputs.files, options,
        [&](const ImportedFile& file, uint64_t, uint64_t) { reported.push_back(file.input->key); });
    ASSERT_TRUE(report.ok()) << report.status().ToString();
    EXPECT_EQ(report->motions, 6u);
    EXPECT_EQ(report->warnings, 1u);
    EXPECT_EQ(report->warned_files, 1u);
    ASSERT_EQ(report->failures.size(), 2u);
    EXPECT_EQ(report->failures[0].input->key, "broken");
    EXPECT_EQ(report->failures[1].input->key, "huge");
    EXPECT_NE(report->failures[1].status.message().find("above the BVH limit of 4 GiB"),
              std::string::npos);
    EXPECT_EQ(reported.size(), 8u) << "the callback sees every file, in input order";
    EXPECT_EQ(reported.front(), "broken");
    EXPECT_EQ(db->Keys(),
              (std::vector<std::string>{"s1/0", "s1/1", "s1/2", "s1/3", "s1/4", "short"}));
    auto warnings = db->Warnings(*db->Find("short"));
    ASSERT_TRUE(warnings.ok());
    ASSERT_EQ(warnings->size(), 1u);
    EXPECT_NE((*warnings)[0].find("short.bvh:"), std::string::npos) << (*warnings)[0];
    EXPECT_GE(report->times.commits, 1u);
  }
}

TEST(BulkImporter, CollidingKeysAreRefusedBeforeAnythingIsWritten) {
  TempDir dir;
  fs::create_directories(dir / "a");
  fs::create_directories(dir / "b");
  const Motion motion = synth::GenerateMotion(synth::CmuLikeSkeleton(), 10, 1);
  ASSERT_TRUE(WriteBvhFile(motion, (dir / "a/walk.bvh").string()).ok());
  ASSERT_TRUE(WriteBvhFile(motion, (dir / "b/walk.bvh").string()).ok());
  InputSet inputs = CollectInputFiles(
      {(dir / "a/walk.bvh").string(), (dir / "b/walk.bvh").string()}, kBvhExtensions, {});
  auto db = Writer(dir / "db");
  ASSERT_NE(db, nullptr);
  const uint64_t generation = db->Stats().generation;
  auto report = ImportFiles(db.get(), inputs.files, {});
  ASSERT_FALSE(report.ok());
  EXPECT_TRUE(report.status().IsInvalidArgument());
  EXPECT_NE(report.status().message().find("a/walk.bvh"), std::string::npos);
  EXPECT_NE(report.status().message().find("b/walk.bvh"), std::string::npos);
  EXPECT_EQ(db->Stats().generation, generation);
  EXPECT_TRUE(db->Keys().empty());
}

}  // namespace
}  // namespace mocapdb::testing
