#include "tests/support/reliability_support.h"

#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>

#include "format/checksum.h"
#include "format/file_format.h"
#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/annotation_import.h"
#include "mocapdb/phase_index.h"
#include "tests/test_support.h"

namespace mocapdb::testing {

namespace ff = file_format;

ScratchDir::ScratchDir() {
  std::filesystem::path base = std::filesystem::exists("/dev/shm")
                                   ? std::filesystem::path("/dev/shm")
                                   : std::filesystem::temp_directory_path();
  std::string pattern = (base / "mocapdb-reliability-XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr) ADD_FAILURE() << "mkdtemp " << pattern;
  path_ = pattern;
}

ScratchDir::~ScratchDir() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

Motion SourceMotion(uint64_t i, uint32_t frames) {
  static const std::shared_ptr<const Skeleton> cmu = synth::CmuLikeSkeleton();
  static const std::vector<std::shared_ptr<const Skeleton>> small = [] {
    std::vector<std::shared_ptr<const Skeleton>> skeletons;
    for (uint32_t joints = 2; joints <= 7; ++joints) {
      skeletons.push_back(synth::SkeletonWithJoints(joints));
    }
    return skeletons;
  }();
  const auto& skeleton = i % 4 == 0 ? cmu : small[i % small.size()];
  return synth::GenerateMotion(skeleton, frames, 1000 + i);
}

Layout LayoutOf(uint64_t i) {
  static constexpr const char* kModes[] = {"full", "frame:7",  "joint", "joint-frame:5",
                                           "full", "frame:16", "joint", "joint-frame:8"};
  static constexpr const char* kCompressions[] = {"none",   "none",   "none",   "none",
                                                  "zstd:1", "zstd:1", "zstd:3", "zstd:1"};
  auto layout = ParseAccessMode(kModes[i % 8]);
  EXPECT_TRUE(layout.ok());
  EXPECT_TRUE(ParseCompression(kCompressions[i % 8], &*layout).ok());
  return *layout;
}

Annotations SourcePhases(uint64_t i, uint32_t version) {
  static constexpr const char* kDribble[] = {"ForwardD", "BackwardD", "StillD"};
  static constexpr const char* kHand[] = {"Rhand", "Lhand"};
  Annotations annotations;
  annotations.channels = {"Dribble", "Hand", "Action"};
  const uint64_t count = 2 + (i + version) % 3;
  const int64_t shift = int64_t{version} * 7000;
  for (uint64_t k = 0; k < count; ++k) {
    const int64_t start = shift + int64_t(k) * 300000;
    annotations.phases.push_back(
        {"Dribble", kDribble[(k + i + version) % 3], start, start + 300000});
    annotations.phases.push_back({"Hand", kHand[(k + i) % 2], start + 50000, start + 250000});
  }
  annotations.phases.push_back({"Action", "Walk", 0, shift + int64_t(count) * 300000});
  return annotations;
}

bool SameMotion(const Motion& a, const Motion& b) {
  return a.frame_count == b.frame_count && a.frame_time == b.frame_time && a.skeleton &&
         b.skeleton && *a.skeleton == *b.skeleton && SameBits(a.rotations, b.rotations) &&
         SameBits(a.translations, b.translations);
}

std::optional<std::vector<PhaseTuple>> ReadAllPhases(const Database& db) {
  auto index = PhaseIndex::Open(db);
  if (!index.ok()) return std::nullopt;
  std::vector<PhaseTuple> phases;
  for (uint32_t label = 0; label < index->label_count(); ++label) {
    const std::string channel(index->ChannelName(index->LabelChannel(label)));
    const std::string value(index->LabelValue(label));
    for (uint32_t group = 0; group < index->GroupCount(label); ++group) {
      const std::string key(index->MotionKey(index->GroupMotion(label, group)));
      const PhaseIndex::IntervalRange range = index->GroupIntervals(label, group);
      for (uint64_t n = range.first; n < range.first + range.count; ++n) {
        const PhaseInterval interval = index->Interval(n);
        phases.emplace_back(key, channel, value, interval.start_us, interval.end_us);
      }
    }
  }
  std::sort(phases.begin(), phases.end());
  return phases;
}

std::vector<PhaseTuple> PhaseTuples(const std::string& key, const Annotations& annotations) {
  std::vector<PhaseTuple> phases;
  for (const AnnotatedPhase& phase : annotations.phases) {
    phases.emplace_back(key, phase.channel, phase.value, phase.start_us, phase.end_us);
  }
  std::sort(phases.begin(), phases.end());
  return phases;
}

void PutMotions(Database* db, uint64_t first, uint64_t count, uint32_t frames) {
  for (uint64_t i = first; i < first + count; ++i) {
    Status status = db->Put(KeyOf(i), SourceMotion(i, frames), LayoutOf(i));
    ASSERT_TRUE(status.ok()) << status.ToString();
  }
  Status status = db->Commit();
  ASSERT_TRUE(status.ok()) << status.ToString();
}

void AnnotateMotions(Database* db, uint64_t first, uint64_t count, uint32_t version) {
  std::vector<std::pair<std::string, Annotations>> motions;
  for (uint64_t i = first; i < first + count; ++i) {
    motions.emplace_back(KeyOf(i), SourcePhases(i, version));
  }
  Status status = StagePhases(db, motions);
  ASSERT_TRUE(status.ok()) << status.ToString();
  status = db->Commit();
  ASSERT_TRUE(status.ok()) << status.ToString();
}

namespace {

template <typename T>
T Load(const std::string& bytes, uint64_t offset) {
  T value{};
  EXPECT_LE(offset + sizeof(T), bytes.size()) << "structure beyond the file";
  if (offset + sizeof(T) <= bytes.size()) std::memcpy(&value, bytes.data() + offset, sizeof(T));
  return value;
}

bool SoundSuperblock(const ff::Superblock& superblock) {
  return std::memcmp(superblock.magic, ff::kMagic.data(), ff::kMagic.size()) == 0 &&
         superblock.checksum ==
             Checksum64(&superblock, ff::kSuperblockChecksummedBytes, ChecksumSeed::kSuperblock);
}

}  // namespace

std::vector<std::pair<uint64_t, uint64_t>> CommittedStates(const std::filesystem::path& path) {
  const std::string bytes = ReadFileOrDie(path);
  std::vector<std::pair<uint64_t, uint64_t>> states;
  for (uint64_t slot = 0; slot < ff::kSuperblockSlots; ++slot) {
    const auto superblock = Load<ff::Superblock>(bytes, slot * ff::kSuperblockSlotSize);
    if (SoundSuperblock(superblock))
      states.emplace_back(superblock.generation, superblock.file_end);
  }
  std::sort(states.begin(), states.end());
  return states;
}

std::vector<FileRegion> MapRegions(const std::filesystem::path& path) {
  const std::string bytes = ReadFileOrDie(path);
  std::vector<FileRegion> regions;
  ff::Superblock newest;
  uint64_t newest_slot = 0;
  for (uint64_t slot = 0; slot < ff::kSuperblockSlots; ++slot) {
    const auto superblock = Load<ff::Superblock>(bytes, slot * ff::kSuperblockSlotSize);
    if (SoundSuperblock(superblock) && superblock.generation > newest.generation) {
      newest = superblock;
      newest_slot = slot;
    }
  }
  EXPECT_GT(newest.generation, 0u) << path << ": no sound superblock";
  auto add = [&](uint64_t begin, uint64_t length, std::string what, std::set<std::string> keys) {
    if (length > 0) regions.push_back({begin, begin + length, std::move(what), std::move(keys)});
  };
  add(newest_slot * ff::kSuperblockSlotSize, sizeof(ff::Superblock),
      "superblock slot " + std::to_string(newest_slot), {});
  add(newest.directory.offset, newest.directory.length, "directory", {});
  add(newest.skeletons.offset, newest.skeletons.length, "skeleton table", {});
  add(newest.sections.offset, newest.sections.length, "section table", {});

  std::vector<std::set<std::string>> skeleton_users(newest.skeletons.count);
  for (uint64_t e = 0; e < newest.entries.count; ++e) {
    const uint64_t at = newest.entries.offset + e * sizeof(ff::MotionEntry);
    const auto entry = Load<ff::MotionEntry>(bytes, at);
    const std::string key = bytes.substr(entry.extent_offset + entry.key_offset, entry.key_length);
    add(at, sizeof(ff::MotionEntry), "entry of " + key, {key});
    add(entry.extent_offset, entry.extent_length, "extent of " + key, {key});
    if (entry.skeleton_id < skeleton_users.size()) skeleton_users[entry.skeleton_id].insert(key);
  }
  for (uint64_t s = 0; s < newest.skeletons.count; ++s) {
    const auto desc =
        Load<ff::SkeletonDesc>(bytes, newest.skeletons.offset + s * sizeof(ff::SkeletonDesc));
    add(desc.offset, desc.length, "skeleton blob " + std::to_string(s), skeleton_users[s]);
  }
  for (uint64_t s = 0; s < newest.sections.count; ++s) {
    const auto desc =
        Load<ff::SectionDesc>(bytes, newest.sections.offset + s * sizeof(ff::SectionDesc));
    const std::string name = bytes.substr(desc.name_offset, desc.name_length);
    // A section belongs to no motion; its readers are PhaseIndex::Open and Check.
    add(desc.name_offset, desc.name_length, "name of section " + name, {"section:" + name});
    add(desc.data_offset, desc.data_length, "section " + name, {"section:" + name});
  }
  std::sort(regions.begin(), regions.end(),
            [](const FileRegion& a, const FileRegion& b) { return a.begin < b.begin; });
  return regions;
}

}  // namespace mocapdb::testing
