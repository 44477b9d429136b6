// Helpers for the reliability tests (with tests/support/database_test_support.h,
// the one support library of tests/engine and tests/reliability): deterministic source motions and
// phases to compare everything read against, a small multi-layout database, a map of which bytes of
// a database file belong to which structure, and a scratch directory on tmpfs (crash and
// concurrency tests commit thousands of times; fdatasync on a disk would dominate their run time
// and prove nothing more: SIGKILL loses no page cache).
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "mocapdb/annotation.h"
#include "mocapdb/database.h"
#include "mocapdb/layout.h"
#include "mocapdb/motion.h"
#include "tests/support/database_test_support.h"

namespace mocapdb::testing {

// A directory under /dev/shm (or the system temp dir when there is no
// /dev/shm), removed with its contents on destruction.
class ScratchDir {
 public:
  ScratchDir();
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// The motion of key number `i`: generated, deterministic, small. Skeletons
// vary with i (the CMU-like 31 joints for i % 4 == 0, else 2 to 7 joints), so
// a database holds several skeletons; generated motion has constant columns.
Motion SourceMotion(uint64_t i, uint32_t frames);

// The phases of key number `i` on the tiers Dribble, Hand and Action;
// `version` changes them (a re-annotation).
Annotations SourcePhases(uint64_t i, uint32_t version = 0);

// "m" + decimal i: the key of SourceMotion(i, ...).
inline std::string KeyOf(uint64_t i) { return NumberedKey("m", i); }

// Layouts in rotation, half of them zstd-compressed.
Layout LayoutOf(uint64_t i);

// Bitwise equality of two arrays (memcmp may not be given the null data() of
// an empty vector).
template <typename T>
bool SameBits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// Bitwise equality of every rotation, translation, the frame count, the frame
// time and the skeleton.
bool SameMotion(const Motion& a, const Motion& b);

// Every phase of a database's index as (key, channel, value, start, end),
// sorted; nullopt if PhaseIndex::Open fails.
using PhaseTuple = std::tuple<std::string, std::string, std::string, int64_t, int64_t>;
std::optional<std::vector<PhaseTuple>> ReadAllPhases(const Database& db);
// The tuples of `annotations` stored under `key`, sorted.
std::vector<PhaseTuple> PhaseTuples(const std::string& key, const Annotations& annotations);

// Commits motions [first, first + count) (key KeyOf(i), SourceMotion(i,
// frames), LayoutOf(i)) in one commit.
void PutMotions(Database* db, uint64_t first, uint64_t count, uint32_t frames);
// Annotates keys [first, first + count) with SourcePhases(i, version), one commit.
void AnnotateMotions(Database* db, uint64_t first, uint64_t count, uint32_t version = 0);

// A byte range of a database file and what it is.
struct FileRegion {
  uint64_t begin = 0;
  uint64_t end = 0;
  std::string what;  // "superblock slot 1", "directory", "extent of m3", ...
  // The motions whose reads depend on these bytes; empty for the structures
  // every read depends on (superblock, tables, directory).
  std::set<std::string> keys;
};

// The (generation, file_end) of every sound superblock of a database file.
std::vector<std::pair<uint64_t, uint64_t>> CommittedStates(const std::filesystem::path& path);

// The regions of the newest committed generation of a database file (parsed
// with the structs of format/file_format*.h), sorted by begin. Fails the test
// if the file is not a sound database.
std::vector<FileRegion> MapRegions(const std::filesystem::path& path);

}  // namespace mocapdb::testing
