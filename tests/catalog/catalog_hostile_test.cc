// Hostile catalogs (spec/catalog.md section 2): every refusal names the
// catalog file and the line, or both files of a key they share; a damaged or
// missing shard is named, never a crash; `mocapdb shard` overwrites nothing.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "mocapdb/catalog.h"
#include "tests/support/reliability_support.h"
#include "tests/test_support.h"

namespace mocapdb {
namespace {

using testing::RunMocapdb;
using testing::TempDir;
using testing::WriteFileOrDie;

class HostileCatalog : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string corpus = (dir_ / "corpus").string();
    ASSERT_EQ(RunMocapdb({"generate", corpus, "--motions", "2", "--frames", "300"}).exit_code, 0);
    for (const char* db : {"a.mocap", "b.mocap"}) {
      auto imported = RunMocapdb({"import", (dir_ / db).string(), corpus});
      ASSERT_EQ(imported.exit_code, 0) << imported.err;
    }
    // c.mocap stores other keys (other_*) and annotates synth_0001, stored in a.mocap.
    auto other = RunMocapdb({"import", (dir_ / "c.mocap").string(), corpus + "/synth_0002.bvh",
                             "--key-prefix", "other_"});
    ASSERT_EQ(other.exit_code, 0) << other.err;
    auto annotated =
        RunMocapdb({"annotate", (dir_ / "a.mocap").string(), corpus + "/synth_0001.eaf"});
    ASSERT_EQ(annotated.exit_code, 0) << annotated.err;
    annotated = RunMocapdb({"annotate", (dir_ / "c.mocap").string(), corpus + "/synth_0001.eaf",
                            "--key", "synth_0001"});
    ASSERT_EQ(annotated.exit_code, 0) << annotated.err;
  }
  std::string Catalog(const std::string& body) {
    const std::string path = (dir_ / "lib.catalog").string();
    WriteFileOrDie(path, "mocapdb-catalog 1\n" + body);
    return path;
  }
  std::string OpenError(const std::string& body) {
    auto catalog = Catalog::Open(Catalog(body));
    EXPECT_FALSE(catalog.ok());
    return catalog.ok() ? "" : std::string(catalog.status().message());
  }
  TempDir dir_;
};

TEST_F(HostileCatalog, AKeyInTwoDatabasesIsRefusedNamingBothFiles) {
  EXPECT_EQ(OpenError("a.mocap\nb.mocap\n"),
            (dir_ / "lib.catalog").string() +
                ": key 'synth_0001' is in both a.mocap (line 2) and b.mocap (line 3)");
}

TEST_F(HostileCatalog, AMissingShardIsNamedWithItsLine) {
  const std::string error = OpenError("a.mocap\n# next\nmissing.mocap\n");
  EXPECT_EQ(error.rfind((dir_ / "lib.catalog").string() + ":4: ", 0), 0u) << error;
  EXPECT_NE(error.find("missing.mocap"), std::string::npos) << error;
}

TEST_F(HostileCatalog, ADamagedShardIsNamedWithItsLine) {
  std::filesystem::copy_file(dir_ / "a.mocap", dir_ / "damaged.mocap");
  std::filesystem::resize_file(dir_ / "damaged.mocap", 100);
  WriteFileOrDie(dir_ / "garbage.mocap", std::string(8192, 'x'));
  for (const char* shard : {"damaged.mocap", "garbage.mocap"}) {
    const std::string error = OpenError(std::string("c.mocap\n") + shard + "\n");
    EXPECT_EQ(error.rfind((dir_ / "lib.catalog").string() + ":3: ", 0), 0u) << error;
    EXPECT_NE(error.find(shard), std::string::npos) << error;
  }
}

TEST_F(HostileCatalog, ADamagedMotionInAShardIsDamageNamingTheShardNeverAbsence) {
  const std::filesystem::path damaged = dir_ / "damaged-a.mocap";
  std::filesystem::copy_file(dir_ / "a.mocap", damaged);
  bool flipped = false;
  for (const testing::FileRegion& region : testing::MapRegions(damaged)) {
    if (region.what != "entry of synth_0002") continue;
    std::fstream file(damaged, std::ios::in | std::ios::out | std::ios::binary);
    file.seekg(static_cast<std::streamoff>((region.begin + region.end) / 2));
    const char byte = static_cast<char>(file.get() ^ 0x5a);
    file.seekp(static_cast<std::streamoff>((region.begin + region.end) / 2));
    file.put(byte);
    flipped = true;
  }
  ASSERT_TRUE(flipped);
  auto catalog = Catalog::Open(Catalog("c.mocap\ndamaged-a.mocap\n"));
  ASSERT_TRUE(catalog.ok()) << catalog.status().ToString();
  const std::string where = (dir_ / "lib.catalog").string() + ":3: ";
  size_t visited = 0;
  Status listed = (*catalog)->ForEachMotion([&](const MotionRef&) { ++visited; });
  EXPECT_TRUE(listed.IsCorruption()) << listed.ToString();
  EXPECT_EQ(std::string(listed.message()).rfind(where, 0), 0u) << listed.ToString();
  EXPECT_EQ(visited, 2u);  // other_synth_0002 and synth_0001 are still read
  auto found = (*catalog)->Find("synth_0002");
  ASSERT_FALSE(found.ok());
  EXPECT_FALSE(found.status().IsNotFound()) << found.status().ToString();
  auto list = RunMocapdb({"list", Catalog("c.mocap\ndamaged-a.mocap\n")});
  EXPECT_EQ(list.exit_code, 1);
  EXPECT_NE(list.err.find(where), std::string::npos) << list.err;
  EXPECT_NE(list.out.find("synth_0001"), std::string::npos) << list.out;
}

TEST_F(HostileCatalog, ACatalogMayNotIncludeACatalog) {
  WriteFileOrDie(dir_ / "inner.catalog", "mocapdb-catalog 1\na.mocap\n");
  EXPECT_EQ(OpenError("c.mocap\ninner.catalog\n"),
            (dir_ / "lib.catalog").string() +
                ":3: inner.catalog is a catalog; catalogs may not include catalogs");
  // Itself included: no loop, the same refusal.
  EXPECT_EQ(OpenError("lib.catalog\n"),
            (dir_ / "lib.catalog").string() +
                ":2: lib.catalog is a catalog; catalogs may not include catalogs");
}

TEST_F(HostileCatalog, AKeyAnnotatedInTwoDatabasesIsRefusedWhenThePhaseIndexIsOpened) {
  auto catalog = Catalog::Open(Catalog("a.mocap\nc.mocap\n"));
  ASSERT_TRUE(catalog.ok()) << catalog.status().ToString();
  auto phases = (*catalog)->OpenPhaseIndex();
  ASSERT_FALSE(phases.ok());
  EXPECT_EQ(phases.status().message(),
            (dir_ / "lib.catalog").string() +
                ": key 'synth_0001' is annotated in both a.mocap (line 2) and c.mocap (line 3)");
  auto query = RunMocapdb({"query", Catalog("a.mocap\nc.mocap\n"), "ForwardD"});
  EXPECT_EQ(query.exit_code, 1);
  EXPECT_NE(query.err.find("annotated in both"), std::string::npos) << query.err;
}

TEST_F(HostileCatalog, AnUnknownKeyIsNotFoundNamingTheCatalogAndTheNearestKey) {
  auto got = RunMocapdb({"get", Catalog("a.mocap\nc.mocap\n"), "other_synth_0003"});
  EXPECT_EQ(got.exit_code, 1);
  EXPECT_NE(got.err.find(dir_.path().string() +
                         "/lib.catalog: no motion 'other_synth_0003' (did you mean "
                         "'other_synth_0002'?)"),
            std::string::npos)
      << got.err;
}

TEST_F(HostileCatalog, ShardOverwritesNothingAndChecksItsArguments) {
  const std::string out = (dir_ / "shards").string();
  auto first =
      RunMocapdb({"shard", (dir_ / "a.mocap").string(), "--into", "2", "--by", "hash", out});
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const auto written = std::filesystem::last_write_time(dir_ / "shards/shard-000.mocapdb");
  auto again =
      RunMocapdb({"shard", (dir_ / "b.mocap").string(), "--into", "2", "--by", "hash", out});
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.err.find("shards/catalog.mocapdb-catalog exists; shard writes only new files"),
            std::string::npos)
      << again.err;
  EXPECT_EQ(std::filesystem::last_write_time(dir_ / "shards/shard-000.mocapdb"), written);

  auto usage = RunMocapdb({"shard", (dir_ / "a.mocap").string(), "--into", "0", "--by", "hash",
                           (dir_ / "none").string()});
  EXPECT_EQ(usage.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "none"));
}

// A FIFO is neither a catalog nor a database: a reading command names it
// and does not wait for a writer (the catalog probe opened it blocking, so
// `mocapdb list FIFO` hung until ctest's timeout before the fix), whether it
// is given as the database or listed in a catalog.
TEST(CatalogPaths, AFifoIsRefusedByNameAndNeverWaitedOn) {
  TempDir dir;
  const std::string fifo = (dir / "motions.mocap").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto listed = RunMocapdb({"list", fifo});
  EXPECT_EQ(listed.exit_code, 1) << listed.err;
  EXPECT_NE(listed.err.find(fifo + ": not a regular file"), std::string::npos) << listed.err;
  WriteFileOrDie(dir / "library.catalog", "mocapdb-catalog 1\nmotions.mocap\n");
  const auto via_catalog = RunMocapdb({"list", (dir / "library.catalog").string()});
  EXPECT_EQ(via_catalog.exit_code, 1) << via_catalog.err;
  EXPECT_NE(via_catalog.err.find("not a regular file"), std::string::npos) << via_catalog.err;
}

}  // namespace
}  // namespace mocapdb
