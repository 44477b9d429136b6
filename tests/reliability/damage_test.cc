// Damage: a database of eight motions in eight layouts (half compressed, six
// skeletons) and a phase index, committed in three generations after the
// empty one, is damaged byte by byte (flips at every 64th offset and at a
// seeded sample), truncated at many lengths and has whole 4 KB pages zeroed.
// After each damage every reader entry point gives an error or exactly the
// source numbers, never a crash or wrong numbers, and every motion none of
// whose bytes were touched stays readable (spec/format.md section 6.4).
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "mocapdb/database.h"
#include "mocapdb/phase_index.h"
#include "tests/support/reliability_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

constexpr uint64_t kMotions = 8;

// What a damaged file must still give.
struct Expectation {
  bool must_open = true;
  std::set<std::string> must_read;  // keys whose verifying reads must succeed
  bool phases_required = true;      // PhaseIndex::Open must succeed (newest generation only)
};

// What a damaged file gave, summed over all cases.
struct Tally {
  int cases = 0;
  int open_failed = 0;
  int reads_failed = 0;  // verifying reads that reported damage
  int check_failed = 0;
};

class DamageTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = new ScratchDir;
    path_ = new std::filesystem::path(*scratch_ / "pristine.mocapdb");
    {
      std::unique_ptr<Database> db = OpenWriter(*path_);
      ASSERT_NE(db, nullptr);
      PutMotions(db.get(), 0, kMotions / 2, 48);             // generation 2 (1: empty)
      PutMotions(db.get(), kMotions / 2, kMotions / 2, 71);  // generation 3
      AnnotateMotions(db.get(), 0, kMotions);                // generation 4
    }
    sources_ = new std::map<std::string, Motion>;
    phases_ = new std::vector<PhaseTuple>;
    for (uint64_t i = 0; i < kMotions; ++i) {
      (*sources_)[KeyOf(i)] = SourceMotion(i, i < kMotions / 2 ? 48 : 71);
      for (const PhaseTuple& phase : PhaseTuples(KeyOf(i), SourcePhases(i))) {
        phases_->push_back(phase);
      }
    }
    std::sort(phases_->begin(), phases_->end());
    pristine_ = new std::string(ReadFileOrDie(*path_));
    regions_ = new std::vector<FileRegion>(MapRegions(*path_));
    newest_generation_ = CommittedStates(*path_).back().first;
  }

  static void TearDownTestSuite() {
    delete regions_;
    delete pristine_;
    delete phases_;
    delete sources_;
    delete path_;
    delete scratch_;
  }

  static std::set<std::string> AllKeys() {
    std::set<std::string> keys;
    for (const auto& [key, motion] : *sources_) keys.insert(key);
    return keys;
  }

  // The expectation for damage to bytes [begin, end) of the pristine file.
  static Expectation ForDamage(uint64_t begin, uint64_t end) {
    Expectation expectation;
    expectation.must_read = AllKeys();
    for (const FileRegion& region : *regions_) {
      if (region.end <= begin || region.begin >= end) continue;
      if (region.what.starts_with("superblock")) {
        // The older slot (every motion, no phase index) takes over.
        expectation.phases_required = false;
      } else if (region.keys.empty()) {
        expectation.must_open = false;  // tables: Open may refuse
        expectation.must_read.clear();
        expectation.phases_required = false;
      } else {
        for (const std::string& key : region.keys) {
          if (key.starts_with("section:")) expectation.phases_required = false;
          expectation.must_read.erase(key);
        }
      }
    }
    return expectation;
  }

  // Reads everything a reader can from `path` and checks it against the
  // sources. `context` names the damage in failure messages.
  static void Exercise(const std::filesystem::path& path, const Expectation& expectation,
                       const std::string& context, Tally* tally) {
    ++tally->cases;
    auto opened = Database::Open(path.string());
    if (!opened.ok()) {
      ++tally->open_failed;
      EXPECT_FALSE(expectation.must_open) << context << ": " << opened.status().ToString();
      EXPECT_FALSE(opened.status().message().empty()) << context;
      return;
    }
    const Database& db = **opened;
    bool every_read_ok = true;
    for (const auto& [key, source] : *sources_) {
      const bool must = expectation.must_read.contains(key);
      if (!ReadsCorrectlyOrFails(db, key, source, must, context)) {
        every_read_ok = false;
        ++tally->reads_failed;
      }
    }
    db.ForEachMotion([&](const MotionRef& ref) {
      EXPECT_TRUE(sources_->contains(std::string(ref.key()))) << context << ": " << ref.key();
      WalkViews(db, ref);
    });

    const uint64_t generation = db.Stats().generation;
    std::optional<std::vector<PhaseTuple>> phases = ReadAllPhases(db);
    if (phases) {
      if (generation == newest_generation_) {
        EXPECT_EQ(*phases, *phases_) << context;
      } else {
        EXPECT_TRUE(phases->empty()) << context << ": generation " << generation;
      }
    } else {
      EXPECT_FALSE(expectation.phases_required && generation == newest_generation_) << context;
      every_read_ok = false;
    }

    std::vector<std::string> problems;
    const Status check = db.Check(&problems);
    EXPECT_EQ(check.ok(), problems.empty()) << context;
    if (!check.ok()) {
      ++tally->check_failed;
      EXPECT_FALSE(check.message().empty()) << context;
    } else {
      EXPECT_TRUE(every_read_ok) << context << ": Check passed a file that does not read";
    }
  }

  // Find + verifying Get of every frame and joint; returns whether it read.
  // Numbers that come back must be the source's, bit for bit.
  static bool ReadsCorrectlyOrFails(const Database& db, const std::string& key,
                                    const Motion& source, bool must, const std::string& context) {
    auto ref = db.Find(key);
    if (!ref.ok()) {
      EXPECT_FALSE(must) << context << ": Find(" << key << "): " << ref.status().ToString();
      EXPECT_TRUE(ref.status().IsCorruption() || ref.status().IsNotFound())
          << context << ": " << ref.status().ToString();
      return false;
    }
    EXPECT_EQ(ref->frame_count(), source.frame_count) << context << " " << key;
    EXPECT_EQ(ref->joint_count(), source.joint_count()) << context << " " << key;
    EXPECT_EQ(ref->translated_count(), source.translated_count()) << context << " " << key;
    if (ref->frame_count() != source.frame_count || ref->joint_count() != source.joint_count() ||
        ref->translated_count() != source.translated_count()) {
      return false;
    }
    auto skeleton = db.GetSkeleton(*ref);
    if (!skeleton.ok()) {
      EXPECT_FALSE(must) << context << ": GetSkeleton(" << key
                         << "): " << skeleton.status().ToString();
      return false;
    }
    EXPECT_TRUE(**skeleton == *source.skeleton) << context << " " << key;

    std::vector<Quat> rotations(source.rotations.size());
    std::vector<Vec3> roots(source.frame_count);
    std::vector<Vec3> translations(source.translations.size());
    GetRequest request;
    request.frames = {0, source.frame_count};
    const Status status = db.Get(*ref, request, {rotations, roots, translations});
    if (!status.ok()) {
      EXPECT_FALSE(must) << context << ": Get(" << key << "): " << status.ToString();
      EXPECT_TRUE(status.IsCorruption()) << context << ": " << status.ToString();
      EXPECT_TRUE(std::all_of(rotations.begin(), rotations.end(),
                              [](const Quat& q) { return std::isnan(q.w); }))
          << context << ": a failed Get must leave NaN";
      return false;
    }
    EXPECT_TRUE(SameBits(rotations, source.rotations)) << context << ": wrong rotations of " << key;
    EXPECT_TRUE(SameBits(translations, source.translations))
        << context << ": wrong translations of " << key;
    for (uint32_t f = 0; f < source.frame_count; ++f) {
      const Vec3 root = source.RootPosition(f);
      if (std::memcmp(&roots[f], &root, sizeof(Vec3)) != 0) {
        ADD_FAILURE() << context << ": wrong root position of " << key << " frame " << f;
        break;
      }
    }
    return true;
  }

  // Views verify nothing; on damaged bytes they may show anything but must stay
  // inside the map.
  static void WalkViews(const Database& db, const MotionRef& ref) {
    volatile float sink = 0;
    for (uint32_t j = 0; j < ref.joint_count(); ++j) {
      auto view = db.Rotations(ref, j, {0, ref.frame_count()});
      if (!view.ok()) continue;
      for (uint32_t f = 0; f < view->size(); ++f) sink = sink + (*view)[f].x;
    }
    for (uint32_t s = 0; s < ref.translated_count(); ++s) {
      auto view = db.Translations(ref, s, {0, ref.frame_count()});
      if (!view.ok()) continue;
      for (uint32_t f = 0; f < view->size(); ++f) sink = sink + (*view)[f].y;
    }
  }

  // A writer on the damaged copy: if it opens and commits, the new motion reads
  // back exactly and the old ones still read correctly or fail.
  static void WriteAfterDamage(const std::filesystem::path& path, const std::string& context) {
    auto writer = Database::Open(path.string(), {.read_only = false});
    if (!writer.ok()) {
      EXPECT_FALSE(writer.status().message().empty()) << context;
      return;
    }
    const Motion fresh = SourceMotion(99, 33);
    if (!(*writer)->Put("fresh", fresh, LayoutOf(3), /*replace=*/true).ok()) return;
    const Status commit = (*writer)->Commit();
    writer->reset();
    if (!commit.ok()) return;
    auto reader = Database::Open(path.string());
    ASSERT_TRUE(reader.ok()) << context
                             << ": after a successful commit: " << reader.status().ToString();
    auto ref = (*reader)->Find("fresh");
    ASSERT_TRUE(ref.ok()) << context << ": " << ref.status().ToString();
    auto back = (*reader)->ReadMotion(*ref, {0, fresh.frame_count});
    ASSERT_TRUE(back.ok()) << context << ": " << back.status().ToString();
    EXPECT_TRUE(SameMotion(*back, fresh)) << context;
    for (const auto& [key, source] : *sources_) {
      ReadsCorrectlyOrFails(**reader, key, source, /*must=*/false, context + " then a commit");
    }
  }

  static void WriteAt(const std::filesystem::path& path, uint64_t offset, const void* bytes,
                      size_t size) {
    const int fd = open(path.c_str(), O_WRONLY);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(pwrite(fd, bytes, size, static_cast<off_t>(offset)), static_cast<ssize_t>(size));
    ASSERT_EQ(close(fd), 0);
  }

  static void Report(const std::string& what, const Tally& tally) {
    std::printf("%s: %d cases, open refused %d, reads refused %d, Check failed %d\n", what.c_str(),
                tally.cases, tally.open_failed, tally.reads_failed, tally.check_failed);
  }

  static ScratchDir* scratch_;
  static std::filesystem::path* path_;
  static std::map<std::string, Motion>* sources_;
  static std::vector<PhaseTuple>* phases_;
  static std::string* pristine_;
  static std::vector<FileRegion>* regions_;
  static uint64_t newest_generation_;
};

ScratchDir* DamageTest::scratch_ = nullptr;
std::filesystem::path* DamageTest::path_ = nullptr;
std::map<std::string, Motion>* DamageTest::sources_ = nullptr;
std::vector<PhaseTuple>* DamageTest::phases_ = nullptr;
std::string* DamageTest::pristine_ = nullptr;
std::vector<FileRegion>* DamageTest::regions_ = nullptr;
uint64_t DamageTest::newest_generation_ = 0;

TEST_F(DamageTest, PristineFileReadsEverything) {
  Tally tally;
  Exercise(*path_, Expectation{}, "pristine", &tally);
  EXPECT_EQ(tally.reads_failed + tally.check_failed + tally.open_failed, 0);
  // The map of regions covers every motion, the index and the metadata.
  std::set<std::string> covered;
  for (const FileRegion& region : *regions_) covered.insert(region.keys.begin(), region.keys.end());
  for (const std::string& key : AllKeys()) EXPECT_TRUE(covered.contains(key)) << key;
  EXPECT_TRUE(covered.contains("section:phase-index"));
  EXPECT_EQ(CommittedStates(*path_).size(), 2u);
}

// Regression: Section() compared names before verifying them, so a flipped
// byte in the stored name "phase-index" made the section look absent and
// PhaseIndex::Open returned an empty index: every phase silently lost.
TEST_F(DamageTest, DamagedSectionNameIsCorruptionNotAnEmptyIndex) {
  const auto name = std::find_if(regions_->begin(), regions_->end(), [](const FileRegion& r) {
    return r.what == "name of section phase-index";
  });
  ASSERT_NE(name, regions_->end());
  std::string bytes = *pristine_;
  bytes[name->begin + 2] ^= 0x20;
  const std::filesystem::path damaged = *scratch_ / "section-name.mocapdb";
  WriteFileOrDie(damaged, bytes);
  auto db = Database::Open(damaged.string());
  ASSERT_TRUE(db.ok()) << db.status().ToString();
  auto section = (*db)->Section("phase-index");
  EXPECT_TRUE(section.status().IsCorruption()) << section.status().ToString();
  auto index = PhaseIndex::Open(**db);
  EXPECT_TRUE(index.status().IsCorruption()) << index.status().ToString();
  EXPECT_FALSE((*db)->Check().ok());
  EXPECT_TRUE((*db)->Find("m3").ok()) << "motions do not depend on the section";
}

TEST_F(DamageTest, FlippedBytesGiveErrorsOrTheSourceNumbers) {
  const std::filesystem::path damaged = *scratch_ / "flipped.mocapdb";
  WriteFileOrDie(damaged, *pristine_);
  std::vector<uint64_t> offsets;
  for (uint64_t offset = 0; offset < pristine_->size(); offset += 64) offsets.push_back(offset);
  std::mt19937_64 random(20240611);
  for (int i = 0; i < 400; ++i) offsets.push_back(random() % pristine_->size());
  Tally tally;
  for (uint64_t offset : offsets) {
    const uint8_t mask = static_cast<uint8_t>(1 + random() % 255);
    const uint8_t original = static_cast<uint8_t>((*pristine_)[offset]);
    const uint8_t flipped = original ^ mask;
    WriteAt(damaged, offset, &flipped, 1);
    Exercise(damaged, ForDamage(offset, offset + 1),
             "byte " + std::to_string(offset) + " ^ " + std::to_string(mask), &tally);
    WriteAt(damaged, offset, &original, 1);
    if (HasFatalFailure()) return;
  }
  Report("flips", tally);
  EXPECT_GT(tally.check_failed, tally.cases / 2) << "most flips hit checksummed bytes";
}

TEST_F(DamageTest, TruncationGivesTheOlderStateOrAnError) {
  const std::vector<std::pair<uint64_t, uint64_t>> states = CommittedStates(*path_);
  ASSERT_EQ(states.size(), 2u);
  const uint64_t older_end = states[0].second;
  std::vector<uint64_t> lengths = {
      0,    1,    7,    8,    255,           256,       4095,          4096,
      4352, 8191, 8192, 8193, older_end - 1, older_end, older_end + 1, pristine_->size() - 1};
  for (uint64_t length = 0; length < pristine_->size(); length += pristine_->size() / 97) {
    lengths.push_back(length);
  }
  const std::filesystem::path damaged = *scratch_ / "truncated.mocapdb";
  Tally tally;
  for (uint64_t length : lengths) {
    WriteFileOrDie(damaged, pristine_->substr(0, length));
    // Below the older state's end nothing committed fits; at or above it the
    // older state (every motion, no phase index) is whole.
    Expectation expectation;
    expectation.must_open = length >= older_end;
    if (length < older_end)
      expectation.must_read.clear();
    else
      expectation.must_read = AllKeys();
    expectation.phases_required = false;
    const std::string context = "truncated to " + std::to_string(length);
    Exercise(damaged, expectation, context, &tally);
    WriteAfterDamage(damaged, context);
    if (HasFatalFailure()) return;
  }
  Report("truncations", tally);
}

TEST_F(DamageTest, ZeroedPagesGiveErrorsOrTheSourceNumbers) {
  const std::filesystem::path damaged = *scratch_ / "zeroed.mocapdb";
  const std::string zeros(4096, '\0');
  Tally tally;
  for (uint64_t page = 0; page < pristine_->size(); page += 4096) {
    std::string bytes = *pristine_;
    const uint64_t end = std::min<uint64_t>(page + 4096, bytes.size());
    bytes.replace(page, end - page, zeros.substr(0, end - page));
    WriteFileOrDie(damaged, bytes);
    const std::string context = "page at " + std::to_string(page) + " zeroed";
    Exercise(damaged, ForDamage(page, end), context, &tally);
    WriteAfterDamage(damaged, context);
    if (HasFatalFailure()) return;
  }
  Report("zeroed pages", tally);
  EXPECT_GT(tally.check_failed, 0);
}

}  // namespace
}  // namespace mocapdb::testing
