// mocapdb annotate: imports ELAN and ANVIL annotation files into a database's
// phase index, keyed by the same rule as import (spec/keys.md).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cli/command.h"
#include "format/file_format.h"
#include "mocapdb/annotation_import.h"
#include "mocapdb/database.h"
#include "mocapdb/input_files.h"
#include "presentation/args.h"
#include "presentation/did_you_mean.h"
#include "presentation/key_args.h"
#include "presentation/plural.h"

namespace mocapdb::cli {
namespace {

constexpr char kUsage[] =
    "usage: mocapdb annotate DB FILES_OR_DIRS... [--key K] [--key-from R] [--key-prefix P]\n"
    "\n"
    "Reads each annotation file (.eaf: ELAN 2.x to 3.0; .anvil: ANVIL, with the\n"
    "specification it names; directories are searched recursively for both) and\n"
    "stores its phases in the phase index of DB, creating DB if it does not exist.\n"
    "Each file belongs to a motion key by the rule of `mocapdb import`: under a\n"
    "directory, its relative path without the extension (subject01/walk.eaf\n"
    "annotates subject01/walk, as import keys subject01/walk.bvh); a file named\n"
    "directly, its stem (006_02.eaf annotates 006_02). The motion need not have\n"
    "raw data yet. Annotating a motion replaces all of its phases; files given\n"
    "together for one key add up. Every file is read before anything is stored:\n"
    "if one cannot be read, nothing is stored.\n"
    "\n"
    "  --key K         the motion key of every file (instead of the rule), 1 to 4096\n"
    "                  bytes\n"
    "%s"
    "\n"
    "Exit status: 0 on success, 1 if a file or the database cannot be read or\n"
    "written (the message names the file and place), 2 on a usage error.\n";

constexpr std::string_view kAnnotationExtensionList[] = {".eaf", ".anvil"};

std::vector<std::string> DistinctKeys(
    const std::vector<std::pair<std::string, Annotations>>& motions) {
  std::vector<std::string> keys;
  for (const auto& [key, annotations] : motions) keys.push_back(key);
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  return keys;
}

// Phases may come before their motion (spec/keys.md), but a key without one is
// more often a typo or a missing BVH: each is named, with the nearest stored key.
size_t WarnKeysWithoutMotion(const Database& db,
                             const std::vector<std::pair<std::string, Annotations>>& motions) {
  size_t count = 0;
  const std::vector<std::string> stored = db.Keys();
  for (const std::string& key : DistinctKeys(motions)) {
    if (std::binary_search(stored.begin(), stored.end(), key)) continue;
    std::fprintf(stderr,
                 "mocapdb annotate: warning: no motion '%s' in %s%s: its phases are stored, but "
                 "its query hits have no frames until a motion is imported under that key\n",
                 key.c_str(), db.path().c_str(), DidYouMean(key, stored).c_str());
    ++count;
  }
  return count;
}

int RunAnnotate(const std::vector<std::string>& argv) {
  static const std::string usage = [] {
    std::string text(sizeof kUsage + sizeof kKeyOptionsHelp, '\0');
    text.resize(std::snprintf(text.data(), text.size(), kUsage, kKeyOptionsHelp));
    return text;
  }();
  Args args({}, {"key", "key-from", "key-prefix"});
  if (auto exit = ParseArgsOrExit("annotate", usage.c_str(), argv, &args)) return *exit;
  if (args.positional().size() < 2) {
    return UsageError("annotate", "expected DB and at least one FILE");
  }
  const std::optional<std::string> key = args.Value("key");
  if (key && (key->empty() || key->size() > file_format::kMaxKeyLength)) {
    return UsageError(
        "annotate", "--key must have 1 to " + std::to_string(file_format::kMaxKeyLength) +
                        " bytes (the database's key limit); it has " + std::to_string(key->size()));
  }
  auto rule = ParseKeyRule(args);
  if (!rule.ok()) return UsageError("annotate", std::string(rule.status().message()));

  for (size_t i = 1; i < args.positional().size(); ++i) {
    const std::filesystem::path named = args.positional()[i];
    std::error_code error;
    // A missing path is CollectInputFiles' to report, with its reason.
    if (!std::filesystem::exists(std::filesystem::symlink_status(named, error))) continue;
    if (std::filesystem::is_directory(named, error)) continue;
    std::string extension = named.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (extension != ".eaf" && extension != ".anvil") {
      return Fail("annotate",
                  Status::InvalidArgument(named.string() +
                                          ": not an annotation file (expected .eaf or .anvil)"));
    }
  }
  InputSet inputs = CollectInputFiles({args.positional().begin() + 1, args.positional().end()},
                                      kAnnotationExtensionList, *rule);
  for (const InputProblem& problem : inputs.problems) {
    std::fprintf(stderr, "mocapdb annotate: %s\n", problem.Message().c_str());
  }
  if (!inputs.problems.empty()) {
    std::fprintf(stderr, "mocapdb annotate: nothing stored\n");
    return 1;
  }
  std::vector<std::pair<std::string, Annotations>> motions;
  for (const InputFile& file : inputs.files) {
    auto annotations = ReadAnnotationFile(file.path);
    if (!annotations.ok()) return Fail("annotate", annotations.status());
    motions.emplace_back(key ? *key : file.key, std::move(*annotations));
  }
  const std::string& db_path = args.positional()[0];
  std::error_code error;
  const bool creating = !std::filesystem::exists(db_path, error);
  auto db = Database::Open(db_path, {.read_only = false, .create_if_missing = true});
  if (!db.ok()) return Fail("annotate", db.status());
  if (Status status = StagePhases(db->get(), motions); !status.ok()) {
    return Fail("annotate", status);
  }
  if (Status status = (*db)->Commit(); !status.ok()) return Fail("annotate", status);
  if (creating) std::printf("created new database %s\n", db_path.c_str());
  size_t phase_count = 0;
  for (size_t i = 0; i < motions.size(); ++i) {
    std::printf("%s: %s on %s -> %s\n", inputs.files[i].path.c_str(),
                Counted(motions[i].second.phases.size(), "phase").c_str(),
                Counted(motions[i].second.channels.size(), "channel").c_str(),
                motions[i].first.c_str());
    phase_count += motions[i].second.phases.size();
  }
  const size_t without_motion = WarnKeysWithoutMotion(**db, motions);
  std::printf(
      "annotated %s (%s) from %s%s\n", Counted(DistinctKeys(motions).size(), "motion").c_str(),
      Counted(phase_count, "phase").c_str(), Counted(motions.size(), "file").c_str(),
      without_motion == 0
          ? ""
          : ("; " + Counted(without_motion, "key has", "keys have") + " no motion").c_str());
  return 0;
}

}  // namespace

MOCAPDB_COMMAND(annotate, "annotate", "import ELAN/ANVIL annotations into the phase index",
                RunAnnotate);

}  // namespace mocapdb::cli
