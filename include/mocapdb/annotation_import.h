// Importing annotation files into a Database's phase index.
//
//   auto annotations = ReadAnnotationFile("006_02.eaf");       // by extension
//   StagePhases(db, {{"006_02", *annotations}});               // replaces 006_02's phases
//   db->Commit();
//
// Each file belongs to a motion key, given by the one key rule of
// mocapdb/motion_keys.h (MotionKeyFor; spec/keys.md).
// The raw motion need not exist: phases are kept in milliseconds and turned
// into frames at query time (spec/phase-index.md).
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "mocapdb/annotation.h"
#include "mocapdb/status.h"

namespace mocapdb {

class Database;

// Reads a .eaf (ELAN) or .anvil (ANVIL) file, chosen by extension (case
// insensitive); other extensions are InvalidArgument.
Result<Annotations> ReadAnnotationFile(const std::filesystem::path& path);

// Stages (PutSection) a phase index in which every motion named in `motions`
// has exactly the phases given (several entries for one key add up), and
// every other motion keeps its phases. The caller commits. The phases kept
// are read from the committed index, so stage once per commit: a second
// StagePhases before Commit replaces the first. A key must have 1 to
// file_format::kMaxKeyLength (4096) bytes, the Database's own key limit;
// others are InvalidArgument and nothing is staged.
// REQUIRES: db opened with read_only = false.
Status StagePhases(Database* db, const std::vector<std::pair<std::string, Annotations>>& motions);

}  // namespace mocapdb
