// The lossy option of the commands (spec/cli.md, spec/format.md 5.3): import
// --compress lossy with the unit rule, info and list --json showing the bound
// and the measured error, relayout to lossless.
#include <gtest/gtest.h>

#include <string>

#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/bvh_writer.h"
#include "tests/cli/strict_json.h"
#include "tests/test_support.h"

namespace mocapdb {
namespace {

using testing::CommandResult;
using testing::ParseJson;
using testing::RunMocapdb;
using testing::TempDir;

// A 90-frame motion on the classic CMU rig (about 24 units tall: its unit is
// not detected, spec/interchange.md 2.3).
std::string ClassicBvh(const TempDir& dir) {
  const std::string path = (dir / "walk.bvh").string();
  EXPECT_TRUE(WriteBvhFile(synth::GenerateMotion(synth::CmuLikeSkeleton(), 90, 5), path).ok());
  return path;
}

TEST(LossyCommands, ImportLossyNeedsTheUnitOfARigWhoseHeightNamesNone) {
  TempDir dir;
  const std::string db = (dir / "db.mocapdb").string();
  const std::string bvh = ClassicBvh(dir);
  const CommandResult refused =
      RunMocapdb({"import", db, bvh, "--compress", "lossy:0.01cm", "--no-features"});
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.err.find("motion 'walk'"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("import --unit"), std::string::npos) << refused.err;
  const CommandResult usage = RunMocapdb({"import", db, bvh, "--compress", "lossy:0.01parsec"});
  EXPECT_EQ(usage.exit_code, 2) << usage.err;
}

TEST(LossyCommands, InfoAndListShowTheBoundAndTheMeasuredError) {
  TempDir dir;
  const std::string db = (dir / "db.mocapdb").string();
  const CommandResult import = RunMocapdb({"import", db, ClassicBvh(dir), "--compress",
                                           "lossy:0.01cm:3cm", "--unit", "cmu", "--no-features"});
  ASSERT_EQ(import.exit_code, 0) << import.err;
  const double cmu = 0.0254 / 0.45;
  const CommandResult info = RunMocapdb({"info", db, "walk", "--json"});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto json = ParseJson(info.out);
  EXPECT_EQ(json["layout"].get<std::string>(), "full+lossy");
  EXPECT_NEAR(json["lossy"]["bound"].get<double>(), 0.0001 / cmu, 1e-7);
  EXPECT_NEAR(json["lossy"]["shell"].get<double>(), 0.03 / cmu, 1e-6);
  EXPECT_NEAR(json["lossy"]["metres_per_unit"].get<double>(), cmu, 1e-12);
  EXPECT_LE(json["lossy"]["max_error"].get<double>(), json["lossy"]["bound"].get<double>());
  EXPECT_LE(json["lossy"]["p99_error"].get<double>(), json["lossy"]["max_error"].get<double>());
  const CommandResult text = RunMocapdb({"info", db, "walk"});
  EXPECT_NE(text.out.find("lossy: virtual vertices at 3 cm"), std::string::npos) << text.out;
  const CommandResult list = RunMocapdb({"list", db, "--json"});
  ASSERT_EQ(list.exit_code, 0) << list.err;
  const auto listed = ParseJson(list.out);
  EXPECT_EQ(listed["motions"][0]["layout"].get<std::string>(), "full+lossy");
  EXPECT_NEAR(listed["motions"][0]["lossy"]["bound"].get<double>(), 0.0001 / cmu, 1e-7);
  // Lossless again: the decoded numbers kept, the lossy record gone.
  const CommandResult relayout = RunMocapdb({"relayout", db, "joint"});
  ASSERT_EQ(relayout.exit_code, 0) << relayout.err;
  const auto after = ParseJson(RunMocapdb({"info", db, "walk", "--json"}).out);
  EXPECT_EQ(after["layout"].get<std::string>(), "joint");
  EXPECT_TRUE(after["lossy"].is_null());
}

}  // namespace
}  // namespace mocapdb
