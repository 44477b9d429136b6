#include "tests/catalog/library_support.h"

#include <gtest/gtest.h>

#include <vector>

#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

bool Run(const std::vector<std::string>& args) {
  const CommandResult result = RunMocapdb(args);
  EXPECT_EQ(result.exit_code, 0) << args[0] << ": " << result.err;
  return result.exit_code == 0;
}

}  // namespace

std::string BuildGeneratedLibrary(const std::filesystem::path& dir) {
  const std::string corpus = (dir / "corpus").string();
  const std::string db = (dir / "whole.mocap").string();
  if (!Run({"generate", corpus, "--motions", "12", "--frames", "400"})) return "";
  if (!Run({"import", db, corpus})) return "";
  std::vector<std::string> annotate = {"annotate", db};
  for (const auto& eaf : FilesUnder(corpus, ".eaf")) annotate.push_back(eaf.string());
  if (!Run(annotate)) return "";
  // Phases of a key no motion is stored under: hits without frames, candidates without raw data.
  return Run({"annotate", db, corpus + "/synth_0001.eaf", "--key", "ghost_0001"}) ? db : "";
}

std::string BuildCmuLibrary(const std::filesystem::path& dir, const std::filesystem::path& data) {
  const std::string db = (dir / "cmu.mocap").string();
  if (!Run({"import", db, (data / "bvh/cmu-iclone/006").string()})) return "";
  if (!Run({"import", db, (data / "bvh/cmu-hahne").string(), "--layout", "frame:10", "--compress",
            "zstd"})) {
    return "";
  }
  std::vector<std::string> annotate = {"annotate", db};
  for (const auto& eaf : FilesUnder(data / "annotations/cmu06/eaf", ".eaf")) {
    annotate.push_back(eaf.string());
  }
  if (!Run(annotate)) return "";
  // Phases on the 31-joint motions too, so that a selection meets candidates of
  // another skeleton with the same joint count (02_01 and 05_06 against 131_*).
  const std::string phases = (data / "annotations/cmu06/eaf/006_10.eaf").string();
  for (const char* key : {"02_01", "05_06", "131_02", "131_03"}) {
    if (!Run({"annotate", db, phases, "--key", key})) return "";
  }
  return db;
}

std::string ShardInto4(const std::string& db, const std::string& by,
                       const std::filesystem::path& out) {
  if (!Run({"shard", db, "--into", "4", "--by", by, out.string()})) return "";
  return (out / "catalog.mocapdb-catalog").string();
}

}  // namespace mocapdb::testing
