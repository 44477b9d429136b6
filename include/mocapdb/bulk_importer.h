// ImportFiles: many BVH files into a Database, the way `mocapdb import` does
// it (spec/keys.md for the keys, spec/limits.md section 4 for the batches).
// Other file formats come in through ImportOptions::formats, a reader per
// extension (`mocapdb import` hands it mocapdb/scene_reader.h for FBX, glTF and
// Collada), so this library itself reads BVH only and links no importer.
//
//   auto inputs = mocapdb::CollectInputFiles({"data/cmu"}, mocapdb::kBvhExtensions, {});
//   auto report = mocapdb::ImportFiles(db.get(), inputs.files, {.layout = layout});
//
// Files are read and parsed on `jobs` threads and stored in input order, so
// the result does not depend on the thread count. Each motion is stored with
// the warnings its BVH reader produced (Database::Warnings). Motions are
// committed in batches: after 64 MB of BVH, or after max(256, a quarter of
// the motions already stored) files, and once at the end; a crash loses at
// most the batch under way, never a committed one.
//
// Errors: two inputs with one key are InvalidArgument naming both paths,
// returned before anything is written. A file that cannot be read or parsed,
// or whose key is already stored (without replace), is a per-file failure in
// the report and the import goes on. Only a database that cannot be written
// ends the import with an error (what was committed before stays).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/database.h"
#include "mocapdb/input_files.h"
#include "mocapdb/layout.h"
#include "mocapdb/status.h"

namespace mocapdb {

inline constexpr std::string_view kBvhExtensionList[] = {".bvh"};
inline constexpr std::span<const std::string_view> kBvhExtensions = kBvhExtensionList;

// One motion of an input file: a BVH file holds one; a scene file one per
// animation, each keyed by the file's key plus its suffix ("#Take 001").
struct FileMotion {
  std::string key_suffix;
  Motion motion;
  std::vector<std::string> warnings;
};

// Reads every motion of the file at `path`; an error names the path. Called on
// the parser threads, several at once: it must be thread-safe.
using MotionFileReader = std::function<Result<std::vector<FileMotion>>(const std::string& path)>;

struct ImportFormat {
  std::string extension;  // lower case with the dot: ".fbx"
  MotionFileReader read;
};

struct ImportOptions {
  Layout layout;
  unsigned jobs = 0;     // parser threads; 0 = the number of CPUs
  bool replace = false;  // replace motions already stored under a key
  // Readers for files whose extension (case-insensitive) is listed; every other
  // file is read as BVH.
  std::vector<ImportFormat> formats;
  // Called on the storing thread right after each motion is staged, so that what
  // it stages (such as the motion's pose-search features) lands in the same
  // commit. What it appends to *warnings is reported with the file's warnings;
  // an error it returns ends the import (nothing of the open batch is committed).
  std::function<Status(Database* db, std::string_view key, const Motion& motion,
                       std::vector<std::string>* warnings)>
      stage_with_motion;
};

// One file's outcome, passed to the callback as it is stored (in input order).
struct ImportedFile {
  const InputFile* input = nullptr;
  // ok, or why the file (or, in a file of several motions, the first of them
  // that failed, named by its key) was skipped
  Status status;
  std::vector<std::string> warnings;  // the reader's, "path:line:col: message"
  uint32_t motions = 0;               // stored from this file
  uint64_t frames = 0;                // of the motions read
};

// Where the import's time went (seconds). The parser columns are summed over
// the parser threads; the others are the storing thread's own wall time.
struct ImportTimes {
  unsigned jobs = 0;
  double wall = 0;    // the whole ImportFiles call
  double read = 0;    // parser threads: reading files
  double parse = 0;   // parser threads: BVH text to motions
  double wait = 0;    // storing thread: waiting for the next parsed file
  double put = 0;     // storing thread: Database::Put (encode, checksum, append)
  double commit = 0;  // storing thread: Database::Commit (metadata, fdatasync)
  uint64_t commits = 0;
};

struct ImportReport {
  uint64_t files = 0;
  uint64_t motions = 0;   // stored
  uint64_t frames = 0;    // of the stored motions
  uint64_t bytes_in = 0;  // input bytes of the files with a stored motion
  uint64_t warnings = 0;  // over all files read
  uint64_t warned_files = 0;
  std::vector<ImportedFile> failures;  // files skipped, with their status
  ImportTimes times;
};

using ImportCallback =
    std::function<void(const ImportedFile& file, uint64_t files_done, uint64_t bytes_done)>;

// REQUIRES: db was opened with read_only = false.
Result<ImportReport> ImportFiles(Database* db, const std::vector<InputFile>& inputs,
                                 const ImportOptions& options, const ImportCallback& on_file = {});

}  // namespace mocapdb
