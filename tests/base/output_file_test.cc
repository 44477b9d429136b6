// Output files and input files (format/output_file.h, format/input_file.h):
// the regressions of issue 12 items 1, 2 and 5 at the level of the one helper
// every command and the compaction use.
#include "mocapdb/output_file.h"

#include <errno.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "base/fault_injection.h"
#include "base/input_file.h"
#include "tests/test_support.h"

namespace mocapdb {
namespace {

namespace fs = std::filesystem;

size_t EntriesIn(const fs::path& dir) {
  return static_cast<size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(OutputFile, DevicesFifosAndDirectoriesAreRefusedAndLeftAlone) {
  testing::TempDir dir;
  const std::string fifo = (dir / "pipe").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // A null device of our own: a defective build must not replace the machine's.
  const std::string device = (dir / "null").string();
  const bool have_device = ::mknod(device.c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0;
  std::vector<std::string> paths = {fifo, dir.path().string()};
  if (have_device) paths.push_back(device);
  for (const std::string& path : paths) {
    for (bool overwrite : {false, true}) {
      Status status =
          WriteOutputFile(path, "bytes", {.overwrite = overwrite, .protected_files = {}});
      EXPECT_TRUE(status.IsInvalidArgument()) << path << ": " << status.ToString();
      EXPECT_NE(status.message().find("not a regular file"), std::string::npos) << status.message();
    }
  }
  struct stat st;
  if (have_device) {
    ASSERT_EQ(::lstat(device.c_str(), &st), 0);
    EXPECT_TRUE(S_ISCHR(st.st_mode)) << "the device was replaced";
  }
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  EXPECT_EQ(EntriesIn(dir.path()), have_device ? 2u : 1u) << "a temporary was left behind";
}

TEST(OutputFile, AnExistingFileIsReplacedOnlyWithOverwriteAndAProtectedOneNever) {
  testing::TempDir dir;
  const fs::path path = dir / "out.bvh";
  testing::WriteFileOrDie(path, "old");
  Status refused =
      WriteOutputFile(path.string(), "new", {.overwrite = false, .protected_files = {}});
  EXPECT_TRUE(refused.IsInvalidArgument()) << refused.ToString();
  EXPECT_NE(refused.message().find("--force"), std::string::npos) << refused.message();
  EXPECT_EQ(testing::ReadFileOrDie(path), "old");
  ASSERT_TRUE(
      WriteOutputFile(path.string(), "new", {.overwrite = true, .protected_files = {}}).ok());
  EXPECT_EQ(testing::ReadFileOrDie(path), "new");

  const fs::path database = dir / "db.mocap";
  testing::WriteFileOrDie(database, "database");
  const fs::path alias = dir / "alias";
  fs::create_symlink(database, alias);
  for (const fs::path& target : {database, alias}) {
    Status status = WriteOutputFile(target.string(), "bvh text",
                                    {.overwrite = true, .protected_files = {database.string()}});
    EXPECT_TRUE(status.IsInvalidArgument()) << target << ": " << status.ToString();
  }
  EXPECT_EQ(testing::ReadFileOrDie(database), "database");
  EXPECT_EQ(EntriesIn(dir.path()), 3u);
}

TEST(OutputFile, ASymbolicLinkIsFollowedAndKept) {
  testing::TempDir dir;
  fs::create_directory(dir / "real");
  const fs::path target = dir / "real" / "file.bvh";
  testing::WriteFileOrDie(target, "old");
  const fs::path link = dir / "link.bvh";
  fs::create_symlink(target, link);
  ASSERT_TRUE(
      WriteOutputFile(link.string(), "new", {.overwrite = true, .protected_files = {}}).ok());
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(testing::ReadFileOrDie(target), "new");
  EXPECT_EQ(EntriesIn(dir / "real"), 1u);
  fs::create_symlink(dir / "missing", dir / "dangling");
  EXPECT_TRUE(
      WriteOutputFile((dir / "dangling").string(), "x", {.overwrite = true, .protected_files = {}})
          .IsInvalidArgument());
}

TEST(OutputFile, ANewFileHonoursTheUmaskAndAReplacedOneKeepsItsMode) {
  testing::TempDir dir;
  const mode_t old_mask = ::umask(027);
  Status created =
      WriteOutputFile((dir / "new").string(), "x", {.overwrite = false, .protected_files = {}});
  ::umask(old_mask);
  ASSERT_TRUE(created.ok()) << created.ToString();
  EXPECT_EQ(fs::status(dir / "new").permissions(),
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);

  testing::WriteFileOrDie(dir / "private", "old");
  fs::permissions(dir / "private", fs::perms::owner_read | fs::perms::owner_write);
  ASSERT_TRUE(
      WriteOutputFile((dir / "private").string(), "new", {.overwrite = true, .protected_files = {}})
          .ok());
  EXPECT_EQ(fs::status(dir / "private").permissions(),
            fs::perms::owner_read | fs::perms::owner_write);
}

TEST(OutputFile, AFailedWriteLeavesNoTemporaryAndTheOldFile) {
  testing::TempDir dir;
  const fs::path path = dir / "out";
  testing::WriteFileOrDie(path, "old");
  for (uint64_t call = 0; call < 4; ++call) {  // create, write, fsync, rename
    ArmFileFault(FileFault::FailWith(call, ENOSPC));
    Status status = WriteOutputFile(path.string(), std::string(1000, 'x'),
                                    {.overwrite = true, .protected_files = {}});
    DisarmFileFault();
    EXPECT_TRUE(status.IsIOError()) << call << ": " << status.ToString();
    EXPECT_EQ(testing::ReadFileOrDie(path), "old") << call;
    EXPECT_EQ(EntriesIn(dir.path()), 1u) << call << ": a temporary was left behind";
  }
}

TEST(InputFile, OnlyRegularFilesUnderTheLimitAreRead) {
  testing::TempDir dir;
  const std::string fifo = (dir / "pipe").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  fs::create_symlink("/dev/zero", dir / "zero.bvh");
  for (const std::string& path :
       {std::string("/dev/zero"), fifo, (dir / "zero.bvh").string(), dir.path().string()}) {
    auto read = ReadInputFile(path);  // a FIFO without a writer must not block
    EXPECT_TRUE(read.status().IsInvalidArgument()) << path << ": " << read.status().ToString();
    EXPECT_NE(read.status().message().find(path), std::string::npos);
  }
  testing::WriteFileOrDie(dir / "small", "0123456789");
  EXPECT_EQ(*ReadInputFile((dir / "small").string()), "0123456789");
  auto big = ReadInputFile((dir / "small").string(), 9);
  EXPECT_TRUE(big.status().IsInvalidArgument()) << big.status().ToString();
  EXPECT_TRUE(ReadInputFile((dir / "none").string()).status().IsNotFound());
}

}  // namespace
}  // namespace mocapdb
