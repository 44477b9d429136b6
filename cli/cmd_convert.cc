// mocapdb convert: motion files straight to another format, no database
// (spec/interchange.md section 7). The reader is chosen by each input's
// extension (ReadAnyMotionFile: BVH, and FBX, glTF and Collada through the scene reader),
// the writer by --to.
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "cli/command.h"
#include "mocapdb/input_files.h"
#include "mocapdb/motion_files.h"
#include "mocapdb/scene_reader.h"
#include "presentation/args.h"
#include "presentation/terminal_text.h"
#include "presentation/writer_args.h"

namespace mocapdb::cli {
namespace {

const std::string kUsage =
    std::string(
        "usage: mocapdb convert IN... --to FORMAT [--out DIR] [--jobs N] [--force]\n"
        "                       [--unit U | --scale S] [--positions]\n"
        "                       [--csv positions|rotations] [--mesh]\n"
        "\n"
        "Converts each IN (a file, or a directory walked recursively for readable\n"
        "files: .bvh, .fbx, .gltf, .glb, .dae) to FORMAT (bvh, gltf, glb, npz, csv), one\n"
        "output per motion (a scene file of several animations: one per animation).\n"
        "An output is named as its input with FORMAT's extension: beside the input,\n"
        "or with --out under DIR at the input's path relative to its directory\n"
        "argument (a file argument: its file name), directories created as needed.\n"
        "A file that cannot be read or written is reported and the others go on.\n"
        "\n"
        "  --to FORMAT         the output format\n"
        "  --out DIR           where the outputs go (default: beside each input)\n"
        "  --jobs N            conversion threads (default: the number of CPUs)\n"
        "  --force             replace existing outputs\n") +
    kWriterOptionsUsage +
    "\n"
    "Exit status: 0 when every file converted, 1 if any could not be read or\n"
    "written, 2 on a usage error.\n";

struct Job {
  InputFile input;
  std::filesystem::path output;  // without the motion's name suffix
};

// The output of motion `name` of a file: `base` itself for a file's only
// motion, `base` with "#NAME" before the extension otherwise ('/' in a name
// becomes '_', so that a name never makes a directory).
std::string OutputPathFor(const std::filesystem::path& base, const std::string& name) {
  if (name.empty()) return base.string();
  std::string safe = name;
  for (char& c : safe) {
    if (c == '/') c = '_';
  }
  std::filesystem::path path = base;
  const std::string extension = path.extension().string();
  return path.replace_extension().string() + "#" + safe + extension;
}

// Converts one file; returns the error message, empty on success.
std::string ConvertOne(const Job& job, MotionFileFormat format, const MotionFileOptions& writer,
                       const OutputFileOptions& output, size_t* motions) {
  auto loaded = ReadAnyMotionFile(job.input.path.string());
  if (!loaded.ok()) return std::string(loaded.status().message());
  std::error_code error;
  if (job.output.has_parent_path()) {
    std::filesystem::create_directories(job.output.parent_path(), error);
    if (error) return job.output.parent_path().string() + ": " + error.message();
  }
  for (const LoadedMotion& motion : *loaded) {
    MotionFileOptions options = writer;
    options.source = motion.name.empty() ? job.input.key : job.input.key + "#" + motion.name;
    const std::string path = OutputPathFor(job.output, motion.name);
    if (Status status = WriteMotionFile(motion.motion, format, path, options, output);
        !status.ok()) {
      return job.input.path.string() + " -> " + std::string(status.message());
    }
    ++*motions;
  }
  return {};
}

int RunConvert(const std::vector<std::string>& argv) {
  std::set<std::string> flags = kWriterFlags, options = kWriterOptions;
  flags.insert("force");
  options.insert({"to", "out", "jobs"});
  options.erase("format");
  Args args(flags, options);
  if (auto exit = ParseArgsOrExit("convert", kUsage.c_str(), argv, &args)) return *exit;
  if (args.positional().empty()) return UsageError("convert", "expected IN...");
  if (!args.Has("to")) return UsageError("convert", "--to FORMAT is required");
  auto format = ParseFormatName(*args.Value("to"));
  if (!format.ok()) {
    return UsageError("convert", std::string(format.status().message()));
  }
  auto writer = WriterOptionsOf(args, *format);
  if (!writer.ok()) {
    return UsageError("convert", std::string(writer.status().message()));
  }
  unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
  if (auto text = args.Value("jobs")) {
    auto parsed = ParseUnsigned(*text, "--jobs");
    if (!parsed.ok() || *parsed < 1 || *parsed > 256) {
      return UsageError("convert", "--jobs " + *text + ": expected 1 to 256");
    }
    jobs = static_cast<unsigned>(*parsed);
  }
  const InputSet inputs =
      CollectInputFiles(args.positional(), ReadableMotionExtensions(), KeyRule{});
  for (const InputProblem& problem : inputs.problems) {
    std::fprintf(stderr, "mocapdb convert: %s\n", Printable(problem.Message()).c_str());
  }
  std::vector<Job> work;
  for (const InputFile& input : inputs.files) {
    std::filesystem::path output = input.path;
    if (auto dir = args.Value("out")) output = std::filesystem::path(*dir) / input.key;
    output.replace_extension(FormatExtension(*format));
    work.push_back({input, output});
  }
  // Two inputs writing one output (a/walk.bvh and b/walk.bvh named with --out)
  // would replace each other: refused, naming both, before anything is written.
  std::map<std::string, const Job*> owners;
  for (const Job& job : work) {
    auto [found, inserted] = owners.emplace(job.output.lexically_normal().string(), &job);
    if (!inserted) {
      return Fail("convert", Status::InvalidArgument(job.input.path.string() + " and " +
                                                     found->second->input.path.string() +
                                                     " would both write " + job.output.string() +
                                                     "; convert them with different --out"));
    }
  }
  const OutputFileOptions output{.overwrite = args.Has("force"), .protected_files = {}};
  std::atomic<size_t> next{0}, failed{0}, motions{0};
  std::mutex print;
  auto worker = [&] {
    for (size_t i = next++; i < work.size(); i = next++) {
      size_t written = 0;
      const std::string error = ConvertOne(work[i], *format, *writer, output, &written);
      motions += written;
      if (error.empty()) continue;
      ++failed;
      std::lock_guard lock(print);
      std::fprintf(stderr, "mocapdb convert: %s\n", Printable(error).c_str());
    }
  };
  std::vector<std::thread> threads;
  for (unsigned t = 1; t < std::min<size_t>(jobs, work.size()); ++t) threads.emplace_back(worker);
  worker();
  for (std::thread& thread : threads) thread.join();
  std::printf("converted %zu of %zu files (%zu motions) to %s\n", work.size() - failed.load(),
              work.size(), motions.load(), std::string(FormatName(*format)).c_str());
  return failed.load() == 0 && inputs.problems.empty() ? 0 : 1;
}

}  // namespace

MOCAPDB_COMMAND(convert, "convert", "convert motion files to bvh, gltf, glb, npz or csv",
                RunConvert);

}  // namespace mocapdb::cli
