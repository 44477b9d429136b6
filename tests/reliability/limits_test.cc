// Limits (spec/limits.md): huge declared sizes, very many joints, very long
// lines, very many motions. Each case runs in a forked child so that its peak
// memory can be measured alone (ru_maxrss of the child, less what it had at
// fork); the bound asserted is generous (a few times the input) but would
// catch an allocation made from a declared count. Where a limit is passed the
// error must be clean and say where.
//
// MOCAPDB_STRESS_MOTIONS sets the count of tiny motions (default 20,000;
// scripts/stress runs 100,000).
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "annotation/elan_reader.h"
#include "format/checksum.h"
#include "format/file_format.h"
#include "mocapdb/bvh_reader.h"
#include "mocapdb/database.h"
#include "mocapdb/phase_query.h"
#include "query/phase_index_builder.h"
#include "tests/support/reliability_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

namespace ff = file_format;

// What a child reported: "" on success, else what went wrong; and how many
// megabytes its peak resident set grew by.
struct ChildResult {
  std::string error;
  double peak_growth_mb = 0;
};

long PeakKb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

// Sanitizers add shadow memory and a quarantine of freed blocks: under them
// the numbers say nothing about mocapdb, so bounds are asserted in plain
// builds only (the behaviour is checked in every build).
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kMemoryIsMeaningful = false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
constexpr bool kMemoryIsMeaningful = false;
#else
constexpr bool kMemoryIsMeaningful = true;
#endif
#else
constexpr bool kMemoryIsMeaningful = true;
#endif

double MemoryBound(double mb) {
  return kMemoryIsMeaningful ? mb : std::numeric_limits<double>::infinity();
}

// The anonymous part of the resident set (heap, stacks; not mapped files).
double RssAnonMb() {
  FILE* status = std::fopen("/proc/self/status", "r");
  if (status == nullptr) return 0;
  char line[256];
  long kb = 0;
  while (std::fgets(line, sizeof(line), status) != nullptr) {
    if (std::sscanf(line, "RssAnon: %ld kB", &kb) == 1) break;
  }
  std::fclose(status);
  return kb / 1024.0;
}

ChildResult RunInChild(const std::function<std::string()>& work) {
  struct Shared {
    char error[1024];
    long growth_kb;
  };
  auto* shared = static_cast<Shared*>(
      mmap(nullptr, sizeof(Shared), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0));
  if (shared == MAP_FAILED) return {"mmap failed", 0};
  std::memset(shared, 0, sizeof(Shared));
  const pid_t child = fork();
  if (child == 0) {
    const long before = PeakKb();
    const std::string error = work();
    shared->growth_kb = PeakKb() - before;
    std::snprintf(shared->error, sizeof(shared->error), "%s", error.c_str());
    _exit(0);
  }
  int status = 0;
  waitpid(child, &status, 0);
  ChildResult result{shared->error, shared->growth_kb / 1024.0};
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) result.error = "the child crashed";
  munmap(shared, sizeof(Shared));
  return result;
}

std::string Describe(const Status& status) { return status.ok() ? "OK" : status.ToString(); }

constexpr char kHeader[] =
    "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition "
    "Zrotation Yrotation Xrotation\n  End Site\n  {\n    OFFSET 0 1 0\n  }\n}\nMOTION\n";

TEST(Limits, HugeDeclaredFrameCountAllocatesNothing) {
  for (const char* frames : {"99999999999", "4294967295", "18446744073709551615"}) {
    std::string text = std::string(kHeader) + "Frames: " + frames + "\nFrame Time: 0.01\n";
    ChildResult empty = RunInChild([&] {
      auto result = ReadBvh(text, {.source_name = "huge.bvh"});
      return result.ok() ? std::string("accepted") : Describe(result.status());
    });
    EXPECT_NE(empty.error.find("huge.bvh:12:"), std::string::npos) << empty.error;
    EXPECT_LT(empty.peak_growth_mb, MemoryBound(16)) << frames;
    text += "1 2 3 4 5 6\n1 2 3 4 5 6\n";
    ChildResult two = RunInChild([&] {
      auto result = ReadBvh(text, {.source_name = "huge.bvh"});
      // The data wins with a warning, or a count beyond 32 bits is refused.
      if (!result.ok()) {
        const std::string error = Describe(result.status());
        return error.find("huge.bvh:12:") != std::string::npos ? std::string() : error;
      }
      return result->motion.frame_count == 2 && !result->warnings.empty()
                 ? std::string()
                 : "frame_count " + std::to_string(result->motion.frame_count);
    });
    EXPECT_EQ(two.error, "") << frames << " frames declared, 2 present";
    EXPECT_LT(two.peak_growth_mb, MemoryBound(16)) << frames;
  }
}

TEST(Limits, HugeChannelCountIsACleanError) {
  for (const char* count : {"7", "4294967297", "99999999999999999999999"}) {
    const std::string text = std::string("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS ") +
                             count + " Zrotation\n}\nMOTION\nFrames: 1\nFrame Time: 0.01\n0\n";
    auto result = ReadBvh(text, {.source_name = "channels.bvh"});
    ASSERT_FALSE(result.ok()) << count;
    EXPECT_NE(result.status().message().find("channels.bvh:5:"), std::string_view::npos)
        << result.status().ToString();
  }
}

// A flat rig: a root and `joints - 1` children, three rotation channels each.
std::string RigWithJoints(size_t joints, uint32_t frames) {
  std::string text =
      "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Yrotation Xrotation\n";
  for (size_t j = 1; j < joints; ++j) {
    text += "JOINT j" + std::to_string(j) +
            "\n{\nOFFSET 1 0 0\nCHANNELS 3 Zrotation Yrotation "
            "Xrotation\n}\n";
  }
  text += "}\nMOTION\nFrames: " + std::to_string(frames) + "\nFrame Time: 0.01\n";
  for (uint32_t f = 0; f < frames; ++f) {
    for (size_t j = 0; j < joints; ++j) text += j % 7 == 0 ? "10 20 30 " : "0 0 0 ";
    text += "\n";
  }
  return text;
}

TEST(Limits, HundredThousandJointsReadStoreAndReadBack) {
  const std::string text = RigWithJoints(100000, 3);
  ScratchDir scratch;
  ChildResult result = RunInChild([&]() -> std::string {
    auto document = ReadBvh(text, {.source_name = "many.bvh"});
    if (!document.ok()) return Describe(document.status());
    const Motion& motion = document->motion;
    if (motion.joint_count() != 100000)
      return "joint count " + std::to_string(motion.joint_count());
    auto db = Database::Open((scratch / "many.mocapdb").string(),
                             {.read_only = false, .create_if_missing = true});
    if (!db.ok()) return Describe(db.status());
    for (const char* mode : {"full", "joint"}) {
      Layout layout = *ParseAccessMode(mode);
      if (Status s = (*db)->Put(mode, motion, layout); !s.ok()) return Describe(s);
    }
    if (Status s = (*db)->Commit(); !s.ok()) return Describe(s);
    for (const char* mode : {"full", "joint"}) {
      auto ref = (*db)->Find(mode);
      if (!ref.ok()) return Describe(ref.status());
      auto back = (*db)->ReadMotion(*ref, {0, motion.frame_count});
      if (!back.ok()) return Describe(back.status());
      if (!SameMotion(*back, motion)) return std::string(mode) + ": numbers differ";
    }
    if (Status s = (*db)->Check(); !s.ok()) return Describe(s);
    return "";
  });
  EXPECT_EQ(result.error, "");
  // The text is 6 MB; the skeleton, 3 frames and two stored copies are a few more.
  EXPECT_LT(result.peak_growth_mb, MemoryBound(200))
      << "peak growth " << result.peak_growth_mb << " MB";
  std::printf("100,000 joints: %.1f MB text, peak growth %.1f MB\n", text.size() / 1e6,
              result.peak_growth_mb);

  auto too_many = ReadBvh(RigWithJoints(100001, 1), {.source_name = "many.bvh"});
  ASSERT_FALSE(too_many.ok());
  EXPECT_NE(too_many.status().message().find("more than 100000 joints"), std::string_view::npos)
      << too_many.status().ToString();
}

TEST(Limits, LinesOfSixtyFourMegabytes) {
  constexpr size_t kLine = size_t{64} << 20;
  // One frame line padded with 64 MB of blanks, and a number of 64 MB digits.
  std::string padded = std::string(kHeader) + "Frames: 1\nFrame Time: 0.01\n1 2 3 4 5";
  padded.append(kLine, ' ');
  padded += "6\n";
  std::string digits = std::string(kHeader) + "Frames: 1\nFrame Time: 0.01\n1 2 3 4 5 6.";
  digits.append(kLine, '0');
  digits += "\n";
  for (const std::string* text : {&padded, &digits}) {
    ChildResult result = RunInChild([&]() -> std::string {
      auto document = ReadBvh(*text, {.source_name = "long.bvh"});
      if (!document.ok()) return Describe(document.status());
      if (document->motion.frame_count != 1) return "frames";
      return document->motion.translations[0].z == 3.0f ? "" : "wrong value";
    });
    EXPECT_EQ(result.error, "");
    EXPECT_LT(result.peak_growth_mb, MemoryBound(64)) << "the reader copies the line";
    std::printf("a 64 MB frame line of %s: peak growth %.1f MB\n",
                text == &padded ? "blanks" : "digits", result.peak_growth_mb);
  }
  // A name of 64 MB: read, then stored and read back through a database.
  std::string name = "HIERARCHY\nROOT ";
  name.append(kLine, 'n');
  name += "\n{\nOFFSET 0 0 0\nCHANNELS 1 Zrotation\n}\nMOTION\nFrames: 1\nFrame Time: 0.01\n5\n";
  ScratchDir scratch;
  ChildResult stored = RunInChild([&]() -> std::string {
    auto document = ReadBvh(name, {.source_name = "name.bvh"});
    if (!document.ok()) return Describe(document.status());
    auto db = Database::Open((scratch / "name.mocapdb").string(),
                             {.read_only = false, .create_if_missing = true});
    if (!db.ok()) return Describe(db.status());
    if (Status s = (*db)->Put("long-name", document->motion, Layout{}); !s.ok()) return Describe(s);
    if (Status s = (*db)->Commit(); !s.ok()) return Describe(s);
    auto ref = (*db)->Find("long-name");
    if (!ref.ok()) return Describe(ref.status());
    auto skeleton = (*db)->GetSkeleton(*ref);
    if (!skeleton.ok()) return Describe(skeleton.status());
    return (*skeleton)->joint(0).name.size() == kLine ? "" : "name changed";
  });
  EXPECT_EQ(stored.error, "");
  EXPECT_LT(stored.peak_growth_mb, MemoryBound(6 * 64)) << "a few copies of the name at most";
  std::printf("a 64 MB joint name read, stored and decoded: peak growth %.1f MB\n",
              stored.peak_growth_mb);
}

TEST(Limits, ElanValueBeyondTheXmlLimitIsACleanError) {
  std::string value(size_t{2} << 20, 'x');
  const std::string text =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<ANNOTATION_DOCUMENT FORMAT=\"3.0\">"
      "<HEADER TIME_UNITS=\"milliseconds\"/><TIME_ORDER><TIME_SLOT TIME_SLOT_ID=\"ts1\" "
      "TIME_VALUE=\"0\"/><TIME_SLOT TIME_SLOT_ID=\"ts2\" TIME_VALUE=\"10\"/></TIME_ORDER>\n"
      "<TIER TIER_ID=\"t\" LINGUISTIC_TYPE_REF=\"l\"><ANNOTATION><ALIGNABLE_ANNOTATION "
      "ANNOTATION_ID=\"a1\" TIME_SLOT_REF1=\"ts1\" TIME_SLOT_REF2=\"ts2\"><ANNOTATION_VALUE>" +
      value +
      "</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION></TIER>"
      "<LINGUISTIC_TYPE LINGUISTIC_TYPE_ID=\"l\" TIME_ALIGNABLE=\"true\"/></ANNOTATION_DOCUMENT>";
  auto result = ReadElan(text, "big.eaf");
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.status().message().find("big.eaf:"), std::string_view::npos)
      << result.status().ToString().substr(0, 300);
}

TEST(Limits, QueriesBeyondLengthOrDepthAreRefused) {
  PhaseIndexBuilder builder;
  builder.Add("k", "Dribble", "ForwardD", 0, 1000);
  const std::vector<std::byte> bytes = builder.Build();
  auto index = PhaseIndex::FromBytes(bytes);
  ASSERT_TRUE(index.ok());
  auto nested = [](int depth) {
    return std::string(depth, '(') + "ForwardD" + std::string(depth, ')');
  };
  EXPECT_TRUE(PhaseQuery::Parse(nested(99), *index).ok());
  auto deep = PhaseQuery::Parse(nested(101), *index);
  EXPECT_TRUE(deep.status().IsInvalidArgument()) << Describe(deep.status());
  auto deep_then = PhaseQuery::Parse(std::string(200, '(') + "ForwardD", *index);
  EXPECT_TRUE(deep_then.status().IsInvalidArgument());
  std::string long_query = "ForwardD";
  while (long_query.size() <= 64 * 1024) long_query += " | ForwardD";
  auto too_long = PhaseQuery::Parse(long_query, *index);
  EXPECT_TRUE(too_long.status().IsInvalidArgument()) << Describe(too_long.status());
}

TEST(Limits, KeysOfOneTo4096Bytes) {
  ScratchDir scratch;
  std::unique_ptr<Database> db = OpenWriter(scratch / "keys.mocapdb");
  ASSERT_NE(db, nullptr);
  const Motion motion = SourceMotion(1, 3);
  EXPECT_TRUE(db->Put(std::string(4096, 'k'), motion, Layout{}).ok());
  EXPECT_TRUE(db->Put(std::string(4097, 'k'), motion, Layout{}).IsInvalidArgument());
  EXPECT_TRUE(db->Put("", motion, Layout{}).IsInvalidArgument());
  ASSERT_TRUE(db->Commit().ok());
  EXPECT_TRUE(db->Find(std::string(4096, 'k')).ok());
}

// Rewrites the newest superblock with `edit` applied and a correct checksum:
// what a hostile writer (not damage) can do.
void EditSuperblock(const std::filesystem::path& path,
                    const std::function<void(ff::Superblock*)>& edit) {
  std::string bytes = ReadFileOrDie(path);
  ff::Superblock newest;
  size_t slot = 0;
  for (size_t s = 0; s < ff::kSuperblockSlots; ++s) {
    ff::Superblock superblock;
    std::memcpy(&superblock, bytes.data() + s * ff::kSuperblockSlotSize, sizeof(superblock));
    if (superblock.generation > newest.generation) {
      newest = superblock;
      slot = s;
    }
  }
  edit(&newest);
  newest.checksum = Checksum64(&newest, ff::kSuperblockChecksummedBytes, ChecksumSeed::kSuperblock);
  std::memcpy(bytes.data() + slot * ff::kSuperblockSlotSize, &newest, sizeof(newest));
  // The other slot is zeroed so that Open cannot fall back to it.
  std::memset(bytes.data() + (1 - slot) * ff::kSuperblockSlotSize, 0, sizeof(newest));
  WriteFileOrDie(path, bytes);
}

TEST(Limits, TablesClaimingHugeCountsAreRefusedWithoutAllocating) {
  ScratchDir scratch;
  const std::filesystem::path pristine = scratch / "pristine.mocapdb";
  {
    std::unique_ptr<Database> db = OpenWriter(pristine);
    ASSERT_NE(db, nullptr);
    PutMotions(db.get(), 0, 4, 10);
    AnnotateMotions(db.get(), 0, 4);
  }
  const std::string bytes = ReadFileOrDie(pristine);
  constexpr uint64_t kHuge = uint64_t{1} << 40;
  const std::vector<std::pair<std::string, std::function<void(ff::Superblock*)>>> edits = {
      {"directory of 2^40 slots",
       [](ff::Superblock* s) {
         s->directory.count = kHuge;
         s->directory.length = kHuge * sizeof(ff::DirectorySlot);
       }},
      {"directory count alone", [](ff::Superblock* s) { s->directory.count = kHuge; }},
      {"2^40 entries",
       [](ff::Superblock* s) {
         s->entries.count = kHuge;
         s->entries.length = kHuge * sizeof(ff::MotionEntry);
       }},
      {"2^40 skeletons",
       [](ff::Superblock* s) {
         s->skeletons.count = kHuge;
         s->skeletons.length = kHuge * sizeof(ff::SkeletonDesc);
       }},
      {"2^40 sections",
       [](ff::Superblock* s) {
         s->sections.count = kHuge;
         s->sections.length = kHuge * sizeof(ff::SectionDesc);
       }},
      {"length wrapping 2^64",
       [](ff::Superblock* s) {
         s->entries.count = (uint64_t{1} << 57) + 1;
         s->entries.length = s->entries.count * sizeof(ff::MotionEntry);
       }},
      {"file_end of 2^62", [](ff::Superblock* s) { s->file_end = uint64_t{1} << 62; }},
      {"table offset past the end",
       [](ff::Superblock* s) { s->directory.offset = s->file_end + 64; }},
  };
  for (const auto& [what, edit] : edits) {
    const std::filesystem::path path = scratch / "hostile.mocapdb";
    WriteFileOrDie(path, bytes);
    EditSuperblock(path, edit);
    ChildResult result = RunInChild([&]() -> std::string {
      auto db = Database::Open(path.string());
      if (db.ok()) return "opened";
      return db.status().IsCorruption() ? "" : Describe(db.status());
    });
    EXPECT_EQ(result.error, "") << what;
    EXPECT_LT(result.peak_growth_mb, MemoryBound(16)) << what;
    std::printf("%s: refused, peak growth %.1f MB\n", what.c_str(), result.peak_growth_mb);
  }
}

int TinyMotionCount() {
  const char* text = std::getenv("MOCAPDB_STRESS_MOTIONS");
  return text ? std::max(1, std::atoi(text)) : 20000;
}

TEST(Limits, ManyTinyMotions) {
  const int count = TinyMotionCount();
  SkeletonBuilder builder;
  builder.AddJoint("root", -1, {0, 0, 0}, {Channel::kZrotation});
  const std::shared_ptr<const Skeleton> skeleton = *builder.Build();
  auto tiny = [&](int i) {
    Motion motion;
    motion.skeleton = skeleton;
    motion.frame_time = 0.01;
    motion.frame_count = 1;
    const float angle = 0.001f * static_cast<float>(i % 1000);
    motion.rotations = {Quat{std::cos(angle), 0, 0, std::sin(angle)}};
    return motion;
  };
  ScratchDir scratch;
  const std::filesystem::path path = scratch / "tiny.mocapdb";
  auto* anon_mb = static_cast<double*>(
      mmap(nullptr, sizeof(double), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0));
  ASSERT_NE(anon_mb, MAP_FAILED);
  ChildResult result = RunInChild([&]() -> std::string {
    const double anon_before = RssAnonMb();
    {
      auto db = Database::Open(path.string(), {.read_only = false, .create_if_missing = true});
      if (!db.ok()) return Describe(db.status());
      // Most in one commit, the rest in batches of 1,000 (each commit rewrites
      // the directory and entry table).
      for (int i = 0; i < count; ++i) {
        if (Status s = (*db)->Put(KeyOf(i), tiny(i), Layout{}); !s.ok()) return Describe(s);
        if ((i + 1 == count * 4 / 5 || (i >= count * 4 / 5 && i % 1000 == 999))) {
          if (Status s = (*db)->Commit(); !s.ok()) return Describe(s);
        }
      }
      if (Status s = (*db)->Commit(); !s.ok()) return Describe(s);
      *anon_mb = RssAnonMb() - anon_before;
    }
    auto db = Database::Open(path.string());
    if (!db.ok()) return Describe(db.status());
    if ((*db)->Stats().motion_count != static_cast<uint64_t>(count)) return "motion count";
    for (int i = 0; i < count; ++i) {
      auto ref = (*db)->Find(KeyOf(i));
      if (!ref.ok()) return Describe(ref.status());
      Quat q;
      GetRequest request;
      request.frames = {0, 1};
      if (Status s = (*db)->Get(*ref, request, {std::span(&q, 1), {}, {}}); !s.ok()) {
        return Describe(s);
      }
      if (std::memcmp(&q, &tiny(i).rotations[0], sizeof(Quat)) != 0) return KeyOf(i) + " differs";
    }
    if (Status s = (*db)->Check(); !s.ok()) return Describe(s);
    return "";
  });
  EXPECT_EQ(result.error, "");
  // The writer's own memory: about 1 KB per staged motion at most (its entry,
  // key and bookkeeping). The resident set also counts the pages of the file
  // it touched through its mappings (every commit reads the previous tables),
  // which on tmpfs are the file itself.
  const double file_mb = std::filesystem::file_size(path) / (1024.0 * 1024.0);
  EXPECT_LT(*anon_mb, MemoryBound(32 + count / 1000.0));
  EXPECT_LT(result.peak_growth_mb, MemoryBound(32 + count / 1000.0 + file_mb));
  std::printf(
      "%d tiny motions: file %.1f MB, writer heap growth %.1f MB, peak RSS growth %.1f MB\n", count,
      file_mb, *anon_mb, result.peak_growth_mb);
  munmap(anon_mb, sizeof(double));
}

}  // namespace
}  // namespace mocapdb::testing
