#include "mocapdb/annotation_import.h"

#include <algorithm>
#include <set>

#include "annotation/anvil_reader.h"
#include "annotation/elan_reader.h"
#include "format/file_format.h"
#include "mocapdb/database.h"
#include "mocapdb/phase_index.h"
#include "query/phase_index_builder.h"

namespace mocapdb {

using file_format::kMaxKeyLength;

Result<Annotations> ReadAnnotationFile(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".eaf") {
    MOCAPDB_ASSIGN_OR_RETURN(ElanDocument document, ReadElanFile(path.string()));
    return std::move(document.annotations);
  }
  if (extension == ".anvil") {
    MOCAPDB_ASSIGN_OR_RETURN(AnvilDocument document, ReadAnvilFile(path.string()));
    return std::move(document.annotations);
  }
  return Status::InvalidArgument(path.string() +
                                 ": not an annotation file (expected .eaf or .anvil)");
}

Status StagePhases(Database* db, const std::vector<std::pair<std::string, Annotations>>& motions) {
  std::set<std::string, std::less<>> keys;
  for (const auto& [key, annotations] : motions) {
    if (key.empty() || key.size() > kMaxKeyLength) {
      return Status::InvalidArgument("a motion key has 1 to " + std::to_string(kMaxKeyLength) +
                                     " bytes; this one has " + std::to_string(key.size()));
    }
    keys.insert(key);
  }
  MOCAPDB_ASSIGN_OR_RETURN(const PhaseIndex old_index, PhaseIndex::Open(*db));
  PhaseIndexBuilder builder;
  builder.AddIndex(old_index, keys);
  for (const auto& [key, annotations] : motions) {
    for (const AnnotatedPhase& phase : annotations.phases) builder.Add(key, phase);
  }
  const std::vector<std::byte> bytes = builder.Build();
  return db->PutSection(kPhaseIndexSection, bytes);
}

}  // namespace mocapdb
