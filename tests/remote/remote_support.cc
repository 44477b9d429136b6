#include "tests/remote/remote_support.h"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "tests/test_support.h"

namespace mocapdb::testing {

void MakeServedDatabase(const std::filesystem::path& work, const std::filesystem::path& db,
                        int motions, int frames, int seed) {
  const std::filesystem::path corpus = work / ("corpus_" + std::to_string(seed));
  auto run = [](const std::vector<std::string>& args) {
    CommandResult result = RunMocapdb(args);
    ASSERT_EQ(result.exit_code, 0) << args[0] << ": " << result.err;
  };
  run({"generate", corpus.string(), "--motions", std::to_string(motions), "--frames",
       std::to_string(frames), "--seed", std::to_string(seed)});
  run({"import", db.string(), corpus.string()});
  std::vector<std::string> annotate = {"annotate", db.string()};
  for (const auto& eaf : FilesUnder(corpus, ".eaf")) annotate.push_back(eaf.string());
  run(annotate);
}

void ExpectSameMotions(const Database& local, const Database& remote) {
  std::vector<std::string> keys = local.Keys();
  ASSERT_EQ(remote.Keys(), keys);
  for (const std::string& key : keys) {
    auto local_ref = local.Find(key);
    auto remote_ref = remote.Find(key);
    ASSERT_TRUE(local_ref.ok() && remote_ref.ok()) << key << ": " << remote_ref.status().message();
    auto a = local.ReadMotion(*local_ref, FrameRange{0, local_ref->frame_count()});
    auto b = remote.ReadMotion(*remote_ref, FrameRange{0, remote_ref->frame_count()});
    ASSERT_TRUE(a.ok() && b.ok()) << key << ": " << b.status().message();
    EXPECT_EQ(a->frame_count, b->frame_count) << key;
    EXPECT_EQ(a->frame_time, b->frame_time) << key;
    EXPECT_EQ(a->skeleton->joint_count(), b->skeleton->joint_count()) << key;
    ASSERT_EQ(a->rotations.size(), b->rotations.size()) << key;
    ASSERT_EQ(a->translations.size(), b->translations.size()) << key;
    EXPECT_EQ(
        std::memcmp(a->rotations.data(), b->rotations.data(), a->rotations.size() * sizeof(Quat)),
        0)
        << key;
    EXPECT_EQ(std::memcmp(a->translations.data(), b->translations.data(),
                          a->translations.size() * sizeof(Vec3)),
              0)
        << key;
  }
}

}  // namespace mocapdb::testing
