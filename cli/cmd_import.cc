// mocapdb import: BVH, FBX, glTF and Collada files into a database through the
// library's bulk importer (mocapdb/bulk_importer.h), which is handed the scene
// reader (mocapdb/scene_reader.h) for the formats other than BVH: keys, warnings
// and errors printed here.
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cli/command.h"
#include "cli/progress.h"
#include "mocapdb/bulk_importer.h"
#include "mocapdb/database.h"
#include "mocapdb/feature_store.h"
#include "mocapdb/input_files.h"
#include "mocapdb/pose_index_store.h"
#include "mocapdb/scene_reader.h"
#include "presentation/args.h"
#include "presentation/key_args.h"
#include "presentation/plural.h"
#include "presentation/terminal_text.h"

namespace mocapdb::cli {
namespace {

constexpr char kUsage[] =
    "usage: mocapdb import DB FILES_OR_DIRS... [--layout L] [--compress C] [--jobs N]\n"
    "                      [--replace] [--key-from R] [--key-prefix P] [--stats]\n"
    "                      [--no-features] [--unit U]\n"
    "\n"
    "Reads BVH, FBX, glTF (.gltf with its buffers, .glb) and Collada (.dae) files\n"
    "(directories are searched recursively for those extensions; links to\n"
    "directories are not followed) and stores each motion in DB (created if\n"
    "missing). A file found under a directory is keyed by its path relative to\n"
    "that directory without the extension (subject01/walk); a file named\n"
    "directly by its stem (walk). A scene file of several animations gives one\n"
    "motion per animation, keyed KEY#NAME (spec/scene-import.md). Two files with\n"
    "one key are an error naming both, before anything is written.\n"
    "\n"
    "  --layout L      the access mode: full (default), frame:P, joint or\n"
    "                  joint-frame:P; the paper's FullAccess, ByFrame:P, ByJoint,\n"
    "                  ByJointAndFrame:P work too (--mode: the old spelling)\n"
    "  --compress C    none (default), zstd, zstd:LEVEL (1-22) or\n"
    "                  lossy[:ERROR[:SHELL]]: no virtual vertex SHELL (default 3cm)\n"
    "                  from any joint moves farther than ERROR (default 0.01cm) in\n"
    "                  any frame; lengths in m, cm, mm, in, ft, cmu or u (the\n"
    "                  skeleton's units), converted by --unit or the rest pose's\n"
    "                  height (spec/format.md 5.3)\n"
    "  --jobs N        parser threads (default: the number of CPUs)\n"
    "  --replace       replace motions whose key is already stored (otherwise they\n"
    "                  are reported and skipped)\n"
    "%s"
    "  --stats         print where the time went (read, parse, store, commit)\n"
    "  --unit U        the unit of FBX, glTF and Collada motions' positions: m\n"
    "                  (default), cm, mm, in, ft or cmu (CMU's inches times 0.45),\n"
    "                  converted from the file's own unit\n"
    "                  (BVH is stored in its file's units, whatever they are;\n"
    "                  --unit then names them for a lossy bound)\n"
    "  --no-features   do not compute the motion-matching features (spec/features.md;\n"
    "                  by default each motion's are computed with the database's\n"
    "                  feature schema, or the default one, and committed with it; a\n"
    "                  motion whose features cannot be computed is stored without\n"
    "                  them, with a warning)\n"
    "\n"
    "Precision: rotations are stored as float32 quaternions and come back within\n"
    "1e-5 rad of the file's Euler angles; positions and offsets are stored as\n"
    "float32 (about 7 significant digits), so -880.362641 reads back as -880.3627.\n"
    "\n"
    "Every warning of the BVH reader (a Frames: count that disagrees with the data,\n"
    "...) is printed with its file, counted in the summary and kept with the motion\n"
    "(`mocapdb info DB KEY`). A progress bar is drawn when stderr is a terminal.\n"
    "A path that cannot be read (missing, unreadable directory, broken link, a\n"
    "device) or a file that does not parse is reported with its reason and\n"
    "skipped; every other file is imported. Exit status: 0 if every file was\n"
    "imported, 1 if any failed or the database cannot be written, 2 on a usage\n"
    "error.\n";

std::optional<double> MetresPerUnit(const std::string& unit) {
  if (unit == "m") return 1.0;
  if (unit == "cm") return 0.01;
  if (unit == "mm") return 0.001;
  if (unit == "in") return 0.0254;
  if (unit == "ft") return 0.3048;
  if (unit == "cmu") return 0.0254 / 0.45;  // CMU's ASF lengths: inches times 0.45
  return std::nullopt;
}

void PrintStats(const ImportReport& report) {
  const ImportTimes& t = report.times;
  std::printf("import stats (%u parser threads, %llu commits):\n", t.jobs,
              static_cast<unsigned long long>(t.commits));
  std::printf("  wall            %8.3f s\n", t.wall);
  std::printf("  parser threads: read %.3f s, parse %.3f s (summed over threads)\n", t.read,
              t.parse);
  std::printf("  store thread:   waiting for parses %.3f s, put %.3f s, commit %.3f s\n", t.wait,
              t.put, t.commit);
  if (t.wall > 0) {
    std::printf("  files in        %8.1f MB/s\n",
                static_cast<double>(report.bytes_in) / 1e6 / t.wall);
  }
}

int RunImport(const std::vector<std::string>& argv) {
  static const std::string usage = [] {
    std::string text(sizeof kUsage + sizeof kKeyOptionsHelp, '\0');
    text.resize(std::snprintf(text.data(), text.size(), kUsage, kKeyOptionsHelp));
    return text;
  }();
  Args args({"replace", "stats", "no-features"},
            {"layout", "compress", "jobs", "key-from", "key-prefix", "unit"});
  args.Rename("mode", "layout");
  if (auto exit = ParseArgsOrExit("import", usage.c_str(), argv, &args)) return *exit;
  if (args.positional().size() < 2) {
    return UsageError("import", "expected DB and FILES_OR_DIRS");
  }
  ImportOptions options;
  auto layout = ParseAccessMode(args.Value("layout").value_or("full"));
  if (!layout.ok()) return UsageError("import", std::string(layout.status().message()));
  options.layout = *layout;
  if (Status status = ParseCompression(args.Value("compress").value_or("none"), &options.layout);
      !status.ok()) {
    return UsageError("import", std::string(status.message()));
  }
  if (auto text = args.Value("jobs")) {
    auto parsed = ParseUnsigned(*text, "--jobs");
    if (!parsed.ok() || *parsed == 0 || *parsed > 256) {
      return UsageError("import", "--jobs " + *text + ": expected 1 to 256");
    }
    options.jobs = static_cast<unsigned>(*parsed);
  }
  options.replace = args.Has("replace");
  SceneReadOptions scene_options;
  if (auto unit = args.Value("unit")) {
    auto metres = MetresPerUnit(*unit);
    if (!metres)
      return UsageError("import", "--unit " + *unit + ": expected m, cm, mm, in, ft or cmu");
    scene_options.metres_per_unit = *metres;
    options.layout.lossy.skeleton_metres_per_unit = *metres;
  }
  for (std::string_view extension : kSceneExtensions) {
    options.formats.push_back(
        {std::string(extension),
         [scene_options](const std::string& path) -> Result<std::vector<FileMotion>> {
           MOCAPDB_ASSIGN_OR_RETURN(std::vector<SceneMotion> read,
                                    ReadSceneFile(path, scene_options));
           std::vector<FileMotion> motions;
           for (SceneMotion& scene : read) {
             motions.push_back(
                 {std::move(scene.key_suffix), std::move(scene.motion), std::move(scene.warnings)});
           }
           return motions;
         }});
  }
  auto rule = ParseKeyRule(args);
  if (!rule.ok()) return UsageError("import", std::string(rule.status().message()));

  const std::string& db_path = args.positional()[0];
  std::vector<std::string_view> extensions(kBvhExtensions.begin(), kBvhExtensions.end());
  extensions.insert(extensions.end(), kSceneExtensions.begin(), kSceneExtensions.end());
  InputSet inputs = CollectInputFiles({args.positional().begin() + 1, args.positional().end()},
                                      extensions, *rule);
  for (const InputProblem& problem : inputs.problems) {
    std::fprintf(stderr, "mocapdb import: %s (skipped)\n", problem.Message().c_str());
  }
  if (std::vector<std::string> collisions = KeyCollisions(inputs.files); !collisions.empty()) {
    for (const std::string& collision : collisions) {
      std::fprintf(stderr, "mocapdb import: %s\n", collision.c_str());
    }
    std::fprintf(stderr,
                 "mocapdb import: %zu key collisions, nothing imported (see --key-from, "
                 "--key-prefix)\n",
                 collisions.size());
    return 1;
  }

  std::error_code exists_error;
  const bool creating = !std::filesystem::exists(db_path, exists_error);
  auto db = Database::Open(db_path, {.read_only = false, .create_if_missing = true});
  if (!db.ok()) return Fail("import", db.status());
  if (creating) std::printf("created new database %s\n", db_path.c_str());
  std::optional<FeatureSchema> schema;
  if (!args.Has("no-features")) {
    auto stored = LoadFeatureSchema(**db);
    if (stored.ok()) {
      schema = std::move(*stored);
    } else if (stored.status().IsNotFound()) {
      schema = FeatureSchema::Default();
      if (Status s = StageFeatureSchema(db->get(), *schema); !s.ok()) return Fail("import", s);
    } else {
      return Fail("import", stored.status());
    }
  }
  size_t featureless = 0;
  if (schema) {
    options.stage_with_motion = [&](Database* target, std::string_view key, const Motion& motion,
                                    std::vector<std::string>* warnings) {
      Status features = StageMotionFeatures(target, key, motion, *schema);
      if (features.ok()) return Status::Ok();
      warnings->push_back(std::string(features.message()) + "; stored without features");
      ++featureless;
      // A replaced motion must not keep the features of its old frames.
      return DeleteMotionFeatures(target, key);
    };
  }
  uint64_t total_bytes = 0;
  for (const InputFile& input : inputs.files) total_bytes += input.bytes;
  ProgressBar progress(inputs.files.size(), total_bytes);
  auto on_file = [&](const ImportedFile& file, uint64_t files_done, uint64_t bytes_done) {
    if (!file.warnings.empty() || !file.status.ok()) progress.Clear();
    for (const std::string& warning : file.warnings) {
      std::fprintf(stderr, "mocapdb import: warning: %s\n", Printable(warning).c_str());
    }
    if (!file.status.ok()) {
      // The one failure the user fixes with an option: say which.
      const bool stored_before =
          !options.replace && file.status.message().find("already exists") != std::string::npos &&
          (*db)->Find(file.input->key).ok();
      std::fprintf(stderr, "mocapdb import: %s (%s skipped%s)\n",
                   Printable(file.status.message()).c_str(),
                   Printable(file.input->path.string()).c_str(),
                   stored_before ? ": `mocapdb import --replace` replaces it" : "");
    }
    progress.Update(files_done, bytes_done);
  };
  auto report = ImportFiles(db->get(), inputs.files, options, on_file);
  progress.Clear();
  if (!report.ok()) return Fail("import", report.status());
  // The pose index `match` maps, of what was just committed (spec/features.md 7.3).
  if (auto rebuild = StagePoseIndex(db->get()); !rebuild.ok()) {
    return Fail("import", rebuild.status());
  }
  if (Status s = (*db)->Commit(); !s.ok()) return Fail("import", s);

  DatabaseStats stats = (*db)->Stats();
  std::printf(
      "imported %s (%s) from %s as %s: %s of files in, database %s (%s, %.3f of the input); "
      "%s in %s\n",
      Counted(report->motions, "motion").c_str(), Counted(report->frames, "frame").c_str(),
      Counted(inputs.files.size(), "file").c_str(), LayoutName(options.layout).c_str(),
      Megabytes(report->bytes_in).c_str(), db_path.c_str(), Megabytes(stats.file_bytes).c_str(),
      report->bytes_in == 0 ? 0.0 : static_cast<double>(stats.file_bytes) / report->bytes_in,
      Counted(report->warnings, "warning").c_str(), Counted(report->warned_files, "file").c_str());
  if (args.Has("stats")) PrintStats(*report);
  if (featureless > 0) {
    std::fprintf(stderr, "mocapdb import: %zu motions stored without features\n", featureless);
  }
  const size_t failed = report->failures.size() + inputs.problems.size();
  if (failed > 0) {
    std::fprintf(stderr, "mocapdb import: %zu of %zu files failed\n", failed,
                 inputs.files.size() + inputs.problems.size());
    return 1;
  }
  return 0;
}

}  // namespace

MOCAPDB_COMMAND(
    import, "import",
    "store BVH, FBX, glTF and Collada files in a database (parallel parse, batched commits)",
    RunImport);

}  // namespace mocapdb::cli
