// End-to-end: a dataset tree with repeated stems imports under path keys, is
// annotated against them, and every command takes and prints keys with '/';
// bad paths among the inputs are reported and the rest imported; the BVH
// reader's warnings survive import (spec/keys.md, spec/format.md 3.4.1).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/bvh_writer.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

namespace fs = std::filesystem;

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// tree/s01/walk.{bvh,eaf}, tree/s02/walk.{bvh,eaf}, tree/run.bvh
fs::path WriteTree(const TempDir& dir) {
  const fs::path tree = dir / "tree";
  uint64_t seed = 1;
  for (const char* name : {"s01/walk", "s02/walk", "run"}) {
    const fs::path bvh = tree / (std::string(name) + ".bvh");
    fs::create_directories(bvh.parent_path());
    const Motion motion = synth::GenerateMotion(synth::CmuLikeSkeleton(), 600, seed++);
    EXPECT_TRUE(WriteBvhFile(motion, bvh.string()).ok());
    if (std::string(name) != "run") {
      WriteFileOrDie(fs::path(bvh).replace_extension(".eaf"),
                     synth::GenerateElan("walk", 600, motion.frame_time, seed));
    }
  }
  return tree;
}

TEST(ImportKeys, ATreeWithRepeatedStemsImportsEveryFileAndAnnotatesAgainstPathKeys) {
  TempDir dir;
  const fs::path tree = WriteTree(dir);
  const std::string db = (dir / "db.mocap").string();
  CommandResult import = RunMocapdb({"import", db, tree.string()});
  ASSERT_EQ(import.exit_code, 0) << import.err;
  EXPECT_TRUE(Contains(import.out, "imported 3 motions")) << import.out;
  CommandResult list = RunMocapdb({"list", db});
  EXPECT_EQ(list.out, "run\t600\t31\tfull\ns01/walk\t600\t31\tfull\ns02/walk\t600\t31\tfull\n");

  CommandResult annotate = RunMocapdb({"annotate", db, tree.string()});
  ASSERT_EQ(annotate.exit_code, 0) << annotate.err;
  EXPECT_TRUE(Contains(annotate.out, "-> s01/walk\n")) << annotate.out;
  EXPECT_TRUE(Contains(annotate.out, "-> s02/walk\n")) << annotate.out;
  CommandResult query = RunMocapdb({"query", db, "Dribble=ForwardD & key=s02/walk", "--json"});
  ASSERT_EQ(query.exit_code, 0) << query.err;
  EXPECT_TRUE(Contains(query.out, "{\"key\":\"s02/walk\"")) << query.out;
  EXPECT_FALSE(Contains(query.out, "s01/walk"));
  EXPECT_FALSE(Contains(query.out, "\"start_frame\":null")) << "the raw motion is found";

  CommandResult get = RunMocapdb({"get", db, "s01/walk", "--frames", "0:1", "--json"});
  ASSERT_EQ(get.exit_code, 0) << get.err;
  EXPECT_TRUE(Contains(get.out, "{\"key\":\"s01/walk\"")) << get.out;
  const fs::path out = dir / "out.bvh";
  CommandResult exported = RunMocapdb({"export", db, "s01/walk", out.string()});
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  EXPECT_TRUE(fs::exists(out));
  CommandResult phases = RunMocapdb({"phases", db, "s02/walk"});
  EXPECT_EQ(phases.exit_code, 0) << phases.err;
  EXPECT_TRUE(Contains(phases.out, "Dribble:")) << phases.out;
  CommandResult info = RunMocapdb({"info", db, "s02/walk"});
  EXPECT_EQ(info.exit_code, 0) << info.err;
  EXPECT_TRUE(Contains(info.out, "key: s02/walk\n")) << info.out;
}

TEST(ImportKeys, CollidingKeysAreAnErrorNamingBothPathsAndNothingIsWritten) {
  TempDir dir;
  const fs::path tree = WriteTree(dir);
  const std::string db = (dir / "db.mocap").string();
  CommandResult stems = RunMocapdb({"import", db, tree.string(), "--key-from", "stem"});
  EXPECT_EQ(stems.exit_code, 1);
  EXPECT_TRUE(Contains(stems.err, "key 'walk' of " + (tree / "s02/walk.bvh").string() +
                                      " is also the key of " + (tree / "s01/walk.bvh").string()))
      << stems.err;
  EXPECT_FALSE(fs::exists(db));
  CommandResult named = RunMocapdb(
      {"import", db, (tree / "s01/walk.bvh").string(), (tree / "s02/walk.bvh").string()});
  EXPECT_EQ(named.exit_code, 1);
  EXPECT_FALSE(fs::exists(db));
  // For annotate, files with one key add up (walk.eaf and walk.anvil of one motion).
  CommandResult annotate = RunMocapdb({"annotate", db, tree.string(), "--key-from", "stem"});
  EXPECT_EQ(annotate.exit_code, 0) << annotate.err;
  EXPECT_TRUE(Contains(annotate.out, "-> walk\n")) << annotate.out;
}

TEST(ImportKeys, KeyFromAndKeyPrefixChooseTheKeys) {
  TempDir dir;
  const fs::path tree = WriteTree(dir);
  const std::string db = (dir / "db.mocap").string();
  ASSERT_EQ(RunMocapdb({"import", db, tree.string(), "--key-prefix", "cmu/"}).exit_code, 0);
  ASSERT_EQ(RunMocapdb({"import", db, (tree / "s01/walk.bvh").string()}).exit_code, 0);
  ASSERT_EQ(RunMocapdb({"import", db, (tree / "run.bvh").string(), "--key-from", "path",
                        "--key-prefix", "x"})
                .exit_code,
            0);
  const std::string listed = RunMocapdb({"list", db}).out;
  for (const std::string key :
       {"cmu/run\t", "cmu/s01/walk\t", "cmu/s02/walk\t", "\nwalk\t", "tree/run\t"}) {
    EXPECT_TRUE(Contains(listed, key)) << key << " in\n" << listed;
  }
  EXPECT_EQ(RunMocapdb({"import", db, tree.string(), "--key-from", "name"}).exit_code, 2);
}

TEST(ImportKeys, BadPathsAreReportedTheRestImportedAndTheExitIsOne) {
  TempDir dir;
  const fs::path tree = WriteTree(dir);
  fs::create_symlink(dir / "nowhere.bvh", tree / "dangling.bvh");
  fs::create_symlink("/dev/zero", tree / "zero.bvh");
  fs::create_symlink("loop.bvh", tree / "loop.bvh");
  fs::create_symlink(".", tree / "s01/self");
  const std::string db = (dir / "db.mocap").string();
  CommandResult result = RunMocapdb({"import", db, tree.string(), (dir / "missing.bvh").string()});
  EXPECT_EQ(result.exit_code, 1) << result.err;
  EXPECT_TRUE(Contains(result.out, "imported 3 motions")) << result.out;
  EXPECT_TRUE(Contains(result.err, (tree / "dangling.bvh").string() + ": broken symbolic link"))
      << result.err;
  EXPECT_TRUE(Contains(result.err, (tree / "loop.bvh").string() + ": broken symbolic link"));
  EXPECT_TRUE(
      Contains(result.err, (tree / "zero.bvh").string() + ": not a regular file (a device)"));
  EXPECT_TRUE(Contains(result.err, (dir / "missing.bvh").string() + ": no such file or directory"));
  EXPECT_TRUE(Contains(result.err, "4 of 7 files failed")) << result.err;
}

TEST(ImportKeys, ReaderWarningsArePrintedCountedAndKeptWithTheMotion) {
  TempDir dir;
  const fs::path file = dir / "short.bvh";
  WriteFileOrDie(file,
                 "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition "
                 "Zposition Zrotation Xrotation Yrotation\n  End Site\n  {\n    OFFSET 0 1 0\n  }\n"
                 "}\nMOTION\nFrames: 250\nFrame Time: 0.0083333\n1 2 3 10 20 30\n");
  const std::string db = (dir / "db.mocap").string();
  CommandResult import = RunMocapdb({"import", db, file.string()});
  ASSERT_EQ(import.exit_code, 0) << import.err;
  EXPECT_TRUE(Contains(import.err, "mocapdb import: warning: " + file.string() + ":"))
      << import.err;
  EXPECT_TRUE(Contains(import.out, "; 1 warning in 1 file")) << import.out;
  CommandResult info = RunMocapdb({"info", db, "short"});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_TRUE(Contains(info.out, "frames: 1\n")) << info.out;
  EXPECT_TRUE(Contains(info.out, "warnings: 1\n  " + file.string() + ":")) << info.out;
  CommandResult json = RunMocapdb({"info", db, "short", "--json"});
  ASSERT_EQ(json.exit_code, 0) << json.err;
  EXPECT_TRUE(Contains(json.out, "\"warnings\":[\"" + file.string() + ":")) << json.out;
  ASSERT_EQ(RunMocapdb({"relayout", db, "joint", "short"}).exit_code, 0);
  EXPECT_TRUE(Contains(RunMocapdb({"info", db, "short"}).out, "warnings: 1\n"));
}

}  // namespace
}  // namespace mocapdb::testing
