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
#include "presentation/key_args.h"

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

int RunAnnotate(const std::vector<std::string>& argv) {
  static const std::string usage = [] {
    std::string text(sizeof kUsage + sizeof kKeyOptionsHelp, '\0');
    text.resize(std::snprintf(text.data(), text.size(), kUsage, kKeyOptionsHelp));
    return text;
  }();
  Args args({}, {"key", "key-from", "key-prefix"});
  if (auto exit = ParseArgsOrExit("annotate", usage.c_str(), argv, &args)) return *exit;
  if (args.positional().size() < 2) {
    return UsageError("annotate", "expected DB and at least one FILE", usage.c_str());
  }
  const std::optional<std::string> key = args.Value("key");
  if (key && (key->empty() || key->size() > file_format::kMaxKeyLength)) {
    return UsageError("annotate",
                      "--key must have 1 to " + std::to_string(file_format::kMaxKeyLength) +
                          " bytes (the database's key limit); it has " +
                          std::to_string(key->size()),
                      usage.c_str());
  }
  auto rule = ParseKeyRule(args);
  if (!rule.ok())
    return UsageError("annotate", std::string(rule.status().message()), usage.c_str());

  for (size_t i = 1; i < args.positional().size(); ++i) {
    const std::filesystem::path named = args.positional()[i];
    std::error_code error;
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
  auto db = Database::Open(args.positional()[0], {.read_only = false, .create_if_missing = true});
  if (!db.ok()) return Fail("annotate", db.status());
  if (Status status = StagePhases(db->get(), motions); !status.ok()) {
    return Fail("annotate", status);
  }
  if (Status status = (*db)->Commit(); !status.ok()) return Fail("annotate", status);
  for (size_t i = 0; i < motions.size(); ++i) {
    std::printf("%s: %zu phases on %zu channels -> %s\n", inputs.files[i].path.c_str(),
                motions[i].second.phases.size(), motions[i].second.channels.size(),
                motions[i].first.c_str());
  }
  return 0;
}

}  // namespace

MOCAPDB_COMMAND(annotate, "annotate", "import ELAN/ANVIL annotations into the phase index",
                RunAnnotate);

}  // namespace mocapdb::cli
