// mocapdb generate: writes a generated corpus (BVH motions and ELAN annotations).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli/command.h"
#include "generated_corpus/splitmix.h"
#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/bvh_writer.h"
#include "presentation/args.h"

namespace mocapdb::cli {
namespace {

constexpr char kUsage[] =
    "usage: mocapdb generate OUTDIR [--motions N] [--frames F] [--seed S] [--long-frames L]\n"
    "                        [--rigs]\n"
    "\n"
    "Writes a generated corpus to OUTDIR (created if missing): N motions on a\n"
    "CMU-like 31-joint skeleton (38 nodes with End Sites) at 120 fps, each F frames\n"
    "of smooth walking-like motion, as synth_NNNN.bvh, and beside each an ELAN 3.0\n"
    "file synth_NNNN.eaf with phases on the tiers Dribble (ForwardD, BackwardD,\n"
    "StillD), Hand (Rhand, Lhand; a child of Dribble) and Action (Walk, SideStep,\n"
    "TurnLeft, TurnRight, Crossover, Shoot). The same seed writes the same bytes.\n"
    "\n"
    "  --motions N       number of motions (default 10, at most 100000)\n"
    "  --frames F        frames per motion (default 600, at most 200000)\n"
    "  --seed S          corpus seed (default 1)\n"
    "  --long-frames L   also write synth_long.bvh/.eaf, one motion of L frames\n"
    "                    (like the paper's 18,000-frame tai chi file; at most 200000)\n"
    "  --rigs            also write rig_STYLE.bvh, one motion of F frames on the\n"
    "                    same skeleton named in each style of spec/features.md\n"
    "                    section 2.1.1 (cmu, mixamo_numbered, ..., unnamed), and\n"
    "                    rig_quadruped.bvh on a four-legged rig (section 2.5)\n";

constexpr uint64_t kMaxMotions = 100000;
constexpr uint64_t kMaxFrames = 200000;
constexpr double kFrameTime = 1.0 / 120;

Status WriteTextFile(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::path temporary = path;
  temporary += ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    if (!out.flush()) return Status::IOError(temporary.string() + ": cannot write");
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) return Status::IOError(path.string() + ": cannot rename: " + error.message());
  return Status::Ok();
}

Status WriteOne(const std::filesystem::path& dir, const std::string& stem, uint32_t frames,
                uint64_t seed,
                std::shared_ptr<const Skeleton> skeleton = synth::CmuLikeSkeleton()) {
  Motion motion = synth::GenerateMotion(std::move(skeleton), frames, seed, kFrameTime);
  MOCAPDB_RETURN_IF_ERROR(WriteBvhFile(motion, (dir / (stem + ".bvh")).string()));
  return WriteTextFile(dir / (stem + ".eaf"), synth::GenerateElan(stem, frames, kFrameTime, seed));
}

Result<uint64_t> Bounded(const Args& args, const std::string& name, uint64_t fallback,
                         uint64_t max) {
  std::optional<std::string> text = args.Value(name);
  if (!text) return fallback;
  MOCAPDB_ASSIGN_OR_RETURN(uint64_t value, ParseUnsigned(*text, "--" + name));
  if (value > max) {
    return Status::InvalidArgument("--" + name + " " + *text + ": at most " + std::to_string(max));
  }
  return value;
}

int RunSynth(const std::vector<std::string>& argv) {
  Args args({"rigs"}, {"motions", "frames", "seed", "long-frames"});
  if (auto exit = ParseArgsOrExit("generate", kUsage, argv, &args)) return *exit;
  if (args.positional().size() != 1) return UsageError("generate", "expected OUTDIR");
  auto motions = Bounded(args, "motions", 10, kMaxMotions);
  auto frames = Bounded(args, "frames", 600, kMaxFrames);
  auto seed = Bounded(args, "seed", 1, UINT64_MAX);
  auto long_frames = Bounded(args, "long-frames", 0, kMaxFrames);
  for (const Status* status :
       {&motions.status(), &frames.status(), &seed.status(), &long_frames.status()}) {
    if (!status->ok()) return UsageError("generate", std::string(status->message()));
  }

  std::filesystem::path dir = args.positional()[0];
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) {
    return Fail("generate", Status::IOError(dir.string() + ": cannot create: " + error.message()));
  }
  int width = std::max<int>(4, static_cast<int>(std::to_string(*motions).size()));
  for (uint64_t i = 0; i < *motions; ++i) {
    std::string number = std::to_string(i + 1);
    std::string stem = "synth_" + std::string(width - number.size(), '0') + number;
    Status status =
        WriteOne(dir, stem, static_cast<uint32_t>(*frames), synth::DeriveSeed(*seed, i));
    if (!status.ok()) return Fail("generate", status);
  }
  if (*long_frames > 0) {
    Status status = WriteOne(dir, "synth_long", static_cast<uint32_t>(*long_frames),
                             synth::DeriveSeed(*seed, UINT64_MAX));
    if (!status.ok()) return Fail("generate", status);
  }
  if (args.Has("rigs")) {
    std::vector<std::pair<std::string, std::shared_ptr<const Skeleton>>> rigs;
    for (synth::RigNaming naming : synth::kAllRigNamings) {
      rigs.emplace_back(synth::RigNamingName(naming), synth::NamedRigSkeleton(naming));
    }
    rigs.emplace_back("quadruped", synth::QuadrupedSkeleton());
    for (size_t i = 0; i < rigs.size(); ++i) {
      Status status = WriteOne(dir, "rig_" + rigs[i].first, static_cast<uint32_t>(*frames),
                               synth::DeriveSeed(*seed, UINT64_MAX - 1 - i), rigs[i].second);
      if (!status.ok()) return Fail("generate", status);
    }
  }
  std::printf("wrote %llu motions of %llu frames%s to %s\n",
              static_cast<unsigned long long>(*motions), static_cast<unsigned long long>(*frames),
              *long_frames > 0 ? " and synth_long" : "", dir.string().c_str());
  return 0;
}

}  // namespace

MOCAPDB_COMMAND(generate, "generate",
                "write a generated corpus of BVH motions and ELAN annotations", RunSynth);

}  // namespace mocapdb::cli
