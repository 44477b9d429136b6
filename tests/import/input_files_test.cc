// The key rule (spec/keys.md) and the input walk: every good file is found,
// every bad path is reported with its reason, nothing throws.
#include "mocapdb/input_files.h"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "mocapdb/bulk_importer.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> KeysOf(const InputSet& set) {
  std::vector<std::string> keys;
  for (const InputFile& file : set.files) keys.push_back(file.key);
  return keys;
}

// The problem reported for a path ending in `tail`, or "" if none.
std::string ReasonFor(const InputSet& set, const std::string& tail) {
  for (const InputProblem& problem : set.problems) {
    if (problem.path.size() >= tail.size() &&
        problem.path.compare(problem.path.size() - tail.size(), tail.size(), tail) == 0) {
      return problem.reason;
    }
  }
  return "";
}

TEST(MotionKeys, DirectoryFilesGetRelativePathsNamedFilesTheirStems) {
  const KeyRule automatic;
  EXPECT_EQ(MotionKeyFor("data/s01/walk.bvh", "data", automatic), "s01/walk");
  EXPECT_EQ(MotionKeyFor("data/s01/walk.bvh", "data/", automatic), "s01/walk");
  EXPECT_EQ(MotionKeyFor("./data/./s01/walk.take2.bvh", "./data", automatic), "s01/walk.take2");
  EXPECT_EQ(MotionKeyFor("data/s01/walk.bvh", "", automatic), "walk");
  EXPECT_EQ(MotionKeyFor("data/s01/walk.bvh", "data", {KeyFrom::kStem, ""}), "walk");
  EXPECT_EQ(MotionKeyFor("./data/s01/walk.bvh", "", {KeyFrom::kPath, ""}), "data/s01/walk");
  EXPECT_EQ(MotionKeyFor("/abs/walk.bvh", "", {KeyFrom::kPath, ""}), "abs/walk");
  EXPECT_EQ(MotionKeyFor("data/s01/walk.bvh", "data", {KeyFrom::kAuto, "cmu/"}), "cmu/s01/walk");
  EXPECT_TRUE(ParseKeyFrom("path").ok());
  EXPECT_FALSE(ParseKeyFrom("name").ok());
}

TEST(InputFiles, RepeatedStemsInATreeGetDistinctKeysAndCollisionsNameBothPaths) {
  TempDir dir;
  fs::create_directories(dir / "tree/a");
  fs::create_directories(dir / "tree/b");
  WriteFileOrDie(dir / "tree/a/walk.bvh", "x");
  WriteFileOrDie(dir / "tree/b/walk.BVH", "x");
  WriteFileOrDie(dir / "tree/b/notes.txt", "x");
  InputSet set = CollectInputFiles({(dir / "tree").string()}, kBvhExtensions, {});
  EXPECT_TRUE(set.problems.empty());
  EXPECT_EQ(KeysOf(set), (std::vector<std::string>{"a/walk", "b/walk"}));
  EXPECT_TRUE(KeyCollisions(set.files).empty());

  InputSet stems =
      CollectInputFiles({(dir / "tree").string()}, kBvhExtensions, {KeyFrom::kStem, ""});
  const std::vector<std::string> collisions = KeyCollisions(stems.files);
  ASSERT_EQ(collisions.size(), 1u);
  EXPECT_NE(collisions[0].find("a/walk.bvh"), std::string::npos) << collisions[0];
  EXPECT_NE(collisions[0].find("b/walk.BVH"), std::string::npos) << collisions[0];
}

TEST(InputFiles, BadPathsAreReportedWithTheirReasonAndGoodOnesKept) {
  TempDir dir;
  fs::create_directories(dir / "tree/sub");
  WriteFileOrDie(dir / "tree/good.bvh", "x");
  WriteFileOrDie(dir / "tree/sub/good2.bvh", "x");
  fs::create_symlink(dir / "nowhere.bvh", dir / "tree/dangling.bvh");
  fs::create_symlink("/dev/zero", dir / "tree/zero.bvh");
  fs::create_symlink("loop.bvh", dir / "tree/loop.bvh");  // refers to itself
  fs::create_symlink(".", dir / "tree/sub/self");         // a directory cycle
  ASSERT_EQ(::mkfifo((dir / "tree/fifo.bvh").c_str(), 0600), 0);
  InputSet set = CollectInputFiles(
      {(dir / "tree").string(), (dir / "missing.bvh").string(), "/dev/null"}, kBvhExtensions, {});
  EXPECT_EQ(KeysOf(set), (std::vector<std::string>{"good", "sub/good2"}));
  EXPECT_NE(ReasonFor(set, "dangling.bvh").find("broken symbolic link"), std::string::npos);
  EXPECT_NE(ReasonFor(set, "loop.bvh").find("broken symbolic link"), std::string::npos);
  EXPECT_EQ(ReasonFor(set, "zero.bvh"), "not a regular file (a device)");
  EXPECT_EQ(ReasonFor(set, "fifo.bvh"), "not a regular file (a FIFO)");
  EXPECT_EQ(ReasonFor(set, "missing.bvh"), "no such file or directory");
  EXPECT_EQ(ReasonFor(set, "/dev/null"), "not a regular file (a device)");
  EXPECT_EQ(set.problems.size(), 6u);
}

// A directory the walk cannot read. Root reads every directory, so as root the
// walk runs in a child that has dropped to the user nobody.
TEST(InputFiles, AnUnreadableSubdirectoryIsReportedAndTheRestIsFound) {
  TempDir dir;
  fs::create_directories(dir / "tree/locked");
  WriteFileOrDie(dir / "tree/good.bvh", "x");
  WriteFileOrDie(dir / "tree/locked/hidden.bvh", "x");
  fs::permissions(dir.path(), fs::perms::all);
  fs::permissions(dir / "tree", fs::perms::all);
  fs::permissions(dir / "tree/good.bvh", fs::perms::all);
  fs::permissions(dir / "tree/locked", fs::perms::none);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    if (::geteuid() == 0 && (::setgid(65534) != 0 || ::setuid(65534) != 0)) ::_exit(3);
    InputSet set = CollectInputFiles({(dir / "tree").string()}, kBvhExtensions, {});
    const bool found_good = set.files.size() == 1 && set.files[0].key == "good";
    const bool reported = set.problems.size() == 1 &&
                          set.problems[0].path == (dir / "tree/locked").string() &&
                          set.problems[0].reason.find("cannot read directory") == 0;
    ::_exit(found_good && reported ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  fs::permissions(dir / "tree/locked", fs::perms::owner_all);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "1: wrong files or problems; 3: could not drop root";
}

}  // namespace
}  // namespace mocapdb::testing
