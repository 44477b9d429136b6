// Damage the reading commands must report, never present as absence or as
// other numbers (issue 29): a newer superblock rejected by a read-only open
// (the older state is shown, with a warning, exit 1 and a JSON field), one
// flipped bit in a stored key, and a flipped bit in the frames `select`
// continues from. Through the real `mocapdb` binary.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "format/file_format.h"
#include "mocapdb/database.h"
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

class ReaderDamage : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    db_ = (*dir_ / "corpus.mocap").string();
    const std::string corpus = (*dir_ / "corpus").string();
    ASSERT_EQ(RunMocapdb({"generate", corpus, "--motions", "3", "--frames", "120"}).exit_code, 0);
    ASSERT_EQ(RunMocapdb({"import", db_, corpus}).exit_code, 0);
    std::vector<std::string> annotate = {"annotate", db_};
    for (const auto& file : testing::FilesUnder(corpus, ".eaf")) annotate.push_back(file.string());
    ASSERT_EQ(RunMocapdb(annotate).exit_code, 0);
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string CopyOfDatabase(const TempDir& dir) {
    const std::string copy = (dir / "copy.mocap").string();
    fs::copy_file(db_, copy);
    return copy;
  }
  static TempDir* dir_;
  static std::string db_;
};
TempDir* ReaderDamage::dir_ = nullptr;
std::string ReaderDamage::db_;

constexpr char kKey[] = "synth_0002";
constexpr char kQuery[] = "Dribble=ForwardD";

TEST_F(ReaderDamage, ARejectedNewerSuperblockIsReportedByEveryReaderNotShownAsTheState) {
  TempDir dir;
  const std::string db = CopyOfDatabase(dir);
  std::string bytes = ReadFileOrDie(db);
  ff::Superblock slots[2];
  std::memcpy(&slots[0], bytes.data(), sizeof(ff::Superblock));
  std::memcpy(&slots[1], bytes.data() + ff::kSuperblockSlotSize, sizeof(ff::Superblock));
  const uint64_t newest = std::max(slots[0].generation, slots[1].generation);
  const uint64_t slot = (newest % 2) * ff::kSuperblockSlotSize;
  bytes[slot + 90] = static_cast<char>(bytes[slot + 90] ^ 4);
  WriteFileOrDie(db, bytes);
  const std::string lost = "generation " + std::to_string(newest) + " is lost";

  const std::vector<std::vector<std::string>> readers = {
      {"list", db},
      {"info", db},
      {"info", db, kKey},
      {"get", db, kKey, "--frames", "0:2"},
      {"query", db, kQuery},
      {"phases", db},
      {"select", db, "--after", kKey, "--query", kQuery}};
  for (const std::vector<std::string>& args : readers) {
    CommandResult result = RunMocapdb(args);
    // The older state is shown (the one before the annotation, for the phase
    // commands), and said to be older.
    EXPECT_EQ(result.exit_code, 1) << args[0] << ": " << result.err;
    EXPECT_TRUE(Has(result.err, "warning:") && Has(result.err, lost))
        << args[0] << ": " << result.err;
    if (args[0] == "list" || args[0] == "info" || args[0] == "get") {
      EXPECT_FALSE(result.out.empty()) << args[0];
    }
  }
  for (const char* command : {"list", "info"}) {
    CommandResult json = RunMocapdb({command, db, "--json"});
    EXPECT_EQ(json.exit_code, 1) << command;
    EXPECT_TRUE(Has(json.out, "\"rejected_newer_state\":[\"")) << json.out;
    EXPECT_TRUE(Has(json.out, lost)) << json.out;
  }
  // A sound file says nothing and has the field empty.
  CommandResult sound = RunMocapdb({"list", db_, "--json"});
  EXPECT_EQ(sound.exit_code, 0) << sound.err;
  EXPECT_TRUE(Has(sound.out, "\"rejected_newer_state\":[]")) << sound.out;
  EXPECT_TRUE(sound.err.empty()) << sound.err;
}

TEST_F(ReaderDamage, OneFlippedBitInAStoredKeyIsCorruptionNamingTheEntryNotAbsence) {
  TempDir dir;
  const std::string db = CopyOfDatabase(dir);
  std::string bytes = ReadFileOrDie(db);
  // The motions are imported before the phase index is written: the first
  // copy of the key is the motion's own.
  const size_t at = bytes.find(kKey);
  ASSERT_NE(at, std::string::npos);
  bytes[at + 3] = static_cast<char>(bytes[at + 3] ^ 1);
  WriteFileOrDie(db, bytes);

  CommandResult get = RunMocapdb({"get", db, kKey, "--frames", "0:1"});
  EXPECT_EQ(get.exit_code, 1);
  EXPECT_TRUE(Has(get.err, "motion entry") && Has(get.err, "key bytes")) << get.err;
  EXPECT_FALSE(Has(get.err, "no motion")) << get.err;
  // Another motion's info is printed, and the damage beside it reported as list does.
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"info", db, "synth_0001"}, {"info", db}, {"list", db}}) {
    CommandResult result = RunMocapdb(args);
    EXPECT_EQ(result.exit_code, 1) << args[0] << " " << args.size();
    EXPECT_TRUE(Has(result.err, "1 of 3 motion entries are damaged")) << result.err;
  }
  CommandResult query = RunMocapdb({"query", db, kQuery, "--json"});
  EXPECT_EQ(query.exit_code, 1) << query.err;
  size_t hits = 0;
  for (size_t line = 0;
       (line = query.out.find(std::string("{\"key\":\"") + kKey, line)) != std::string::npos;
       ++line) {
    ++hits;
    const std::string text = query.out.substr(line, query.out.find('\n', line) - line);
    EXPECT_TRUE(Has(text, "\"damaged\":true")) << text;
  }
  EXPECT_GT(hits, 0u) << query.out;
}

TEST_F(ReaderDamage, AFlippedBitInTheFramesSelectContinuesFromIsAnErrorNotAnotherDistance) {
  TempDir dir;
  const std::string db = CopyOfDatabase(dir);
  std::string last_frames;
  {
    auto opened = Database::Open(db);
    ASSERT_TRUE(opened.ok());
    auto motion = (*opened)->Find(kKey);
    ASSERT_TRUE(motion.ok());
    const uint32_t end = motion->frame_count();
    auto view = (*opened)->Rotations(*motion, 1, {end - 8, end});
    ASSERT_TRUE(view.ok()) << view.status().ToString();
    last_frames.assign(reinterpret_cast<const char*>(&(*view)[0]), 8 * sizeof(Quat));
  }
  CommandResult before = RunMocapdb({"select", db, "--after", kKey, "--query", kQuery, "--json"});
  ASSERT_EQ(before.exit_code, 0) << before.err;
  std::string bytes = ReadFileOrDie(db);
  const size_t at = bytes.find(last_frames);
  ASSERT_NE(at, std::string::npos);
  // The lowest mantissa bit of one float: a finite, slightly other rotation.
  bytes[at + 4] = static_cast<char>(bytes[at + 4] ^ 1);
  WriteFileOrDie(db, bytes);

  CommandResult after = RunMocapdb({"select", db, "--after", kKey, "--query", kQuery, "--json"});
  EXPECT_EQ(after.exit_code, 1) << after.out;
  EXPECT_TRUE(Has(after.err, "checksum") && Has(after.err, "current motion")) << after.err;
  EXPECT_EQ(RunMocapdb({"get", db, kKey}).exit_code, 1);
}

}  // namespace
}  // namespace mocapdb
