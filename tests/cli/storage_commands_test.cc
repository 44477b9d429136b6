// Issue 12 part A through the real `mocapdb` binary: output paths (export,
// rewrite, synthesize --out), inputs that are not regular files, superblock
// damage reported by check (and --repair), damage that list, info, query
// and select must report instead of presenting it as absence, and the stale
// temporaries of killed compactions.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "format/checksum.h"
#include "format/file_format.h"
#include "tests/test_support.h"

namespace mocapdb {
namespace {

namespace fs = std::filesystem;
namespace ff = file_format;
using testing::CommandResult;
using testing::ReadFileOrDie;
using testing::RunMocapdb;
using testing::TempDir;
using testing::WriteFileOrDie;

bool Has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

ff::Superblock NewestSuperblockOf(const std::string& bytes) {
  ff::Superblock slots[2];
  std::memcpy(&slots[0], bytes.data(), sizeof(ff::Superblock));
  std::memcpy(&slots[1], bytes.data() + ff::kSuperblockSlotSize, sizeof(ff::Superblock));
  return slots[0].generation > slots[1].generation ? slots[0] : slots[1];
}

class StorageCommands : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    db_ = (*dir_ / "corpus.mocap").string();
    const std::string corpus = (*dir_ / "corpus").string();
    CommandResult synth = RunMocapdb({"generate", corpus, "--motions", "3", "--frames", "60"});
    ASSERT_EQ(synth.exit_code, 0) << synth.err;
    CommandResult import = RunMocapdb({"import", db_, corpus});
    ASSERT_EQ(import.exit_code, 0) << import.err;
    std::vector<std::string> annotate = {"annotate", db_};
    for (const auto& file : testing::FilesUnder(corpus, ".eaf")) annotate.push_back(file.string());
    ASSERT_EQ(RunMocapdb(annotate).exit_code, 0);
    CommandResult list = RunMocapdb({"list", db_});
    ASSERT_EQ(list.exit_code, 0) << list.err;
    key_ = list.out.substr(0, list.out.find('\t'));
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  // A copy of the corpus database to damage.
  static std::string CopyOfDatabase(const TempDir& dir) {
    const std::string copy = (dir / "copy.mocap").string();
    fs::copy_file(db_, copy);
    return copy;
  }
  static TempDir* dir_;
  static std::string db_;
  static std::string key_;
};
TempDir* StorageCommands::dir_ = nullptr;
std::string StorageCommands::db_;
std::string StorageCommands::key_;

// A character device of our own (the null device's numbers) in `dir`, so that
// a defective build cannot replace the machine's /dev/null; empty when the
// process may not create device nodes.
std::string PrivateNullDevice(const TempDir& dir) {
  const std::string path = (dir / "null").string();
  return ::mknod(path.c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0 ? path : std::string();
}

TEST_F(StorageCommands, ExportRefusesDevicesFifosDirectoriesAndTheDatabase) {
  TempDir dir;
  const std::string fifo = (dir / "fifo").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string device = PrivateNullDevice(dir);
  const std::string before = ReadFileOrDie(db_);
  std::vector<std::string> outputs = {fifo, dir.path().string(), db_};
  if (!device.empty()) outputs.push_back(device);
  for (const std::string& out : outputs) {
    for (bool force : {false, true}) {
      std::vector<std::string> args = {"export", db_, key_, out};
      if (force) args.push_back("--force");
      CommandResult result = RunMocapdb(args);
      EXPECT_EQ(result.exit_code, 1) << out << ": " << result.out;
      EXPECT_TRUE(Has(result.err, out)) << result.err;
    }
  }
  struct stat st;
  if (!device.empty()) {
    ASSERT_EQ(::lstat(device.c_str(), &st), 0);
    EXPECT_TRUE(S_ISCHR(st.st_mode)) << "the device was replaced by a regular file";
  }
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  EXPECT_EQ(ReadFileOrDie(db_), before) << "the database was overwritten";
}

TEST_F(StorageCommands, OutputsAreNewFilesUnlessForcedAndHonourTheUmask) {
  TempDir dir;
  const std::string out = (dir / "out.bvh").string();
  CommandResult first = RunMocapdb({"export", db_, key_, out});
  ASSERT_EQ(first.exit_code, 0) << first.err;
  struct stat st;
  ASSERT_EQ(::stat(out.c_str(), &st), 0);
  const mode_t mask = ::umask(0);
  ::umask(mask);
  EXPECT_EQ(st.st_mode & 0777, 0666u & ~mask);
  const std::string exported = ReadFileOrDie(out);
  CommandResult again = RunMocapdb({"export", db_, key_, out, "--frames", "0:5"});
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_TRUE(Has(again.err, "--force")) << again.err;
  EXPECT_EQ(ReadFileOrDie(out), exported);
  EXPECT_EQ(RunMocapdb({"export", db_, key_, out, "--frames", "0:5", "--force"}).exit_code, 0);
  EXPECT_NE(ReadFileOrDie(out), exported);

  CommandResult in_place = RunMocapdb({"rewrite", out, out});
  EXPECT_EQ(in_place.exit_code, 1) << in_place.err;
  EXPECT_EQ(RunMocapdb({"rewrite", out, out, "--force"}).exit_code, 0);
  EXPECT_EQ(RunMocapdb({"rewrite", out, dir.path().string(), "--force"}).exit_code, 1);
  CommandResult synthesize = RunMocapdb({"synthesize", db_, "--start", key_, "--queries",
                                         "Dribble=ForwardD", "--out", db_, "--force"});
  EXPECT_EQ(synthesize.exit_code, 1);
  EXPECT_TRUE(Has(synthesize.err, "is the database")) << synthesize.err;
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

TEST_F(StorageCommands, InputsThatAreNotRegularFilesAreAClearError) {
  TempDir dir;
  fs::create_symlink("/dev/zero", dir / "zero.bvh");
  for (const std::string& in : {std::string("/dev/zero"), (dir / "zero.bvh").string()}) {
    CommandResult inspect = RunMocapdb({"inspect", in});
    EXPECT_EQ(inspect.exit_code, 1) << in;
    EXPECT_TRUE(Has(inspect.err, "not a regular file")) << inspect.err;
  }
}

TEST_F(StorageCommands, CheckReportsADamagedNewestSuperblockAndRepairsOnlyWhenAsked) {
  TempDir dir;
  const std::string db = CopyOfDatabase(dir);
  std::string bytes = ReadFileOrDie(db);
  const ff::Superblock newest = NewestSuperblockOf(bytes);
  const uint64_t slot = (newest.generation % 2) * ff::kSuperblockSlotSize;
  bytes[slot + 90] = static_cast<char>(bytes[slot + 90] ^ 4);
  WriteFileOrDie(db, bytes);
  CommandResult check = RunMocapdb({"check", db});
  EXPECT_EQ(check.exit_code, 1) << check.out;
  EXPECT_TRUE(Has(check.out, "generation " + std::to_string(newest.generation) + " is lost"))
      << check.out;
  CommandResult writer = RunMocapdb({"rm", db, key_});
  EXPECT_EQ(writer.exit_code, 1);
  EXPECT_TRUE(Has(writer.err, "--repair")) << writer.err;
  CommandResult repair = RunMocapdb({"check", db, "--repair"});
  EXPECT_EQ(repair.exit_code, 0) << repair.out << repair.err;
  EXPECT_TRUE(Has(repair.out, "repaired:")) << repair.out;
  EXPECT_EQ(RunMocapdb({"check", db}).exit_code, 0);
}

TEST_F(StorageCommands, AZeroedEntryTableIsReportedByListInfoQueryAndSelect) {
  TempDir dir;
  const std::string db = CopyOfDatabase(dir);
  std::string bytes = ReadFileOrDie(db);
  const ff::Superblock newest = NewestSuperblockOf(bytes);
  std::memset(bytes.data() + newest.entries.offset, 0, newest.entries.length);
  WriteFileOrDie(db, bytes);

  CommandResult list = RunMocapdb({"list", db});
  EXPECT_EQ(list.exit_code, 1);
  EXPECT_TRUE(Has(list.err, "3 of 3 motion entries are damaged")) << list.err;
  CommandResult info = RunMocapdb({"info", db});
  EXPECT_EQ(info.exit_code, 1);
  EXPECT_TRUE(Has(info.out, "damaged: 3")) << info.out;
  CommandResult query = RunMocapdb({"query", db, "Dribble=ForwardD"});
  EXPECT_EQ(query.exit_code, 1);
  EXPECT_TRUE(Has(query.out, "frames damaged")) << query.out;
  EXPECT_FALSE(Has(query.out, "frames -")) << query.out;
  CommandResult json = RunMocapdb({"query", db, "Dribble=ForwardD", "--json"});
  EXPECT_EQ(json.exit_code, 1);
  EXPECT_TRUE(Has(json.out, "\"damaged\":true")) << json.out;
  CommandResult select = RunMocapdb({"select", db, "--after", key_, "--query", "Dribble=ForwardD"});
  EXPECT_EQ(select.exit_code, 1) << select.out;
}

TEST_F(StorageCommands, TheNextWriterRemovesWhatKilledCompactionsLeftAndNothingElse) {
  TempDir dir;
  const std::string db = CopyOfDatabase(dir);
  const std::string stale = (dir / ".copy.mocap.tmp-123456789").string();
  const std::string in_use = (dir / ".copy.mocap.tmp-42").string();
  const std::string other = (dir / ".copy.mocap.tmp-notdigits").string();
  const std::string another_file = (dir / ".other.mocap.tmp-1").string();
  for (const std::string& path : {stale, in_use, other, another_file}) {
    WriteFileOrDie(path, std::string(4096, '\0'));
  }
  // A compaction still running holds its temporary's lock.
  const int held = ::open(in_use.c_str(), O_RDONLY | O_CLOEXEC);
  ASSERT_GE(held, 0);
  ASSERT_EQ(::flock(held, LOCK_EX), 0);
  CommandResult rm = RunMocapdb({"rm", db, key_});
  ::close(held);
  ASSERT_EQ(rm.exit_code, 0) << rm.err;
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(in_use));
  EXPECT_TRUE(fs::exists(other));
  EXPECT_TRUE(fs::exists(another_file));
}

}  // namespace
}  // namespace mocapdb
