// End-to-end tests of the database subcommands: import, info, list, get,
// export, relayout, rm, check, compact, through the real `mocapdb` binary.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <string>
#include <vector>

#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/bvh_reader.h"
#include "mocapdb/bvh_writer.h"
#include "mocapdb/database.h"
#include "mocapdb/sample.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::string Shortest(float value) {
  char text[32];
  auto result = std::to_chars(text, text + sizeof(text), value);
  return std::string(text, result.ptr);
}

// Three generated BVH files and one broken one under dir/bvh.
struct Corpus {
  explicit Corpus(const TempDir& dir) : root(dir / "bvh") {
    std::filesystem::create_directories(root / "sub");
    for (int i = 0; i < 3; ++i) {
      Motion motion = synth::GenerateMotion(synth::CmuLikeSkeleton(), 50 + 10 * i, 7 + i);
      std::filesystem::path path =
          (i == 2 ? root / "sub" : root) / ("walk" + std::to_string(i) + ".bvh");
      EXPECT_TRUE(WriteBvhFile(motion, path.string()).ok());
      paths.push_back(path);
    }
    WriteFileOrDie(root / "broken.bvh", "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n");
  }
  std::filesystem::path root;
  std::vector<std::filesystem::path> paths;
};

TEST(DbCommands, ImportReportsABadFileImportsTheRestAndSummarizes) {
  TempDir dir;
  Corpus corpus(dir);
  std::string db = (dir / "db.mocap").string();
  CommandResult result = RunMocapdb({"import", db, corpus.root.string(), "--jobs", "2"});
  EXPECT_EQ(result.exit_code, 1) << result.err;
  EXPECT_TRUE(Contains(result.err, "broken.bvh")) << result.err;
  EXPECT_TRUE(Contains(result.err, "1 of 4 files failed")) << result.err;
  EXPECT_TRUE(Contains(result.out, "imported 3 motions (180 frames)")) << result.out;
  EXPECT_TRUE(Contains(result.out, "of files in")) << result.out;
  EXPECT_FALSE(Contains(result.err, "\r")) << "no progress bar when stderr is not a terminal";
  CommandResult list = RunMocapdb({"list", db});
  EXPECT_EQ(list.exit_code, 0);
  EXPECT_EQ(list.out, "sub/walk2\t70\t31\tfull\nwalk0\t50\t31\tfull\nwalk1\t60\t31\tfull\n");
  CommandResult check = RunMocapdb({"check", db});
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
  EXPECT_TRUE(Contains(check.out, "ok: 3 motions"));
}

TEST(DbCommands, ImportRefusesExistingKeysUnlessReplaceAndTakesEveryMode) {
  TempDir dir;
  Corpus corpus(dir);
  std::string db = (dir / "db.mocap").string();
  std::string file = corpus.paths[0].string();
  // --mode is the old spelling of --layout: accepted, with a warning.
  CommandResult old_spelling = RunMocapdb({"import", db, file, "--mode", "ByJointandFrame:10"});
  EXPECT_EQ(old_spelling.exit_code, 0) << old_spelling.err;
  EXPECT_TRUE(Contains(old_spelling.err, "mocapdb import: warning: --mode is now --layout"))
      << old_spelling.err;
  CommandResult again = RunMocapdb({"import", db, file});
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_TRUE(Contains(again.err, "already exists")) << again.err;
  CommandResult replaced =
      RunMocapdb({"import", db, file, "--replace", "--layout", "frame:5", "--compress", "zstd:5"});
  EXPECT_EQ(replaced.exit_code, 0) << replaced.err;
  CommandResult info = RunMocapdb({"info", db, "walk0"});
  EXPECT_EQ(info.exit_code, 0);
  EXPECT_TRUE(Contains(info.out, "layout: frame:5+zstd:5 (ByFrame:5, zstd)")) << info.out;
  EXPECT_TRUE(Contains(info.out, "fragments: 10")) << info.out;
  EXPECT_EQ(RunMocapdb({"import", db, file, "--layout", "sideways"}).exit_code, 2);
  EXPECT_EQ(RunMocapdb({"import", db, file, "--compress", "zstd:99"}).exit_code, 2);
  EXPECT_EQ(RunMocapdb({"import", db, (dir / "missing").string()}).exit_code, 1);
}

TEST(DbCommands, ImportBatchesGrowWithTheDatabaseSoFewerCommitsRewriteItsMetadata) {
  // Every commit rewrites the directory and entry table of everything stored
  // (spec/limits.md). 6,000 tiny files in batches of 256 would take 24
  // commits (generation 25); batches of a quarter of what is stored take 12 (generation 13).
  TempDir dir;
  std::filesystem::create_directories(dir / "bvh");
  auto skeleton = synth::SkeletonWithJoints(5);
  for (int i = 0; i < 6000; ++i) {
    Motion motion = synth::GenerateMotion(skeleton, 5, i);
    std::string name = std::to_string(i);
    name += ".bvh";
    ASSERT_TRUE(WriteBvhFile(motion, (dir / "bvh" / name).string()).ok());
  }
  std::string db = (dir / "db.mocap").string();
  ASSERT_EQ(RunMocapdb({"import", db, (dir / "bvh").string()}).exit_code, 0);
  CommandResult info = RunMocapdb({"info", db});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_TRUE(Contains(info.out, "motions: 6000 ")) << info.out;
  size_t at = info.out.find("generation: ");
  ASSERT_NE(at, std::string::npos) << info.out;
  EXPECT_LE(std::stoi(info.out.substr(at + 12)), 13) << info.out;
}

TEST(DbCommands, GetJsonHoldsTheSelectedJointsInOrderWithTheReaderNumbers) {
  TempDir dir;
  Corpus corpus(dir);
  std::string db = (dir / "db.mocap").string();
  ASSERT_EQ(RunMocapdb({"import", db, corpus.paths[1].string(), "--layout", "joint"}).exit_code, 0);
  CommandResult result =
      RunMocapdb({"get", db, "walk1", "--frames", "3:5", "--joints", "LeftUpLeg,Hips", "--json"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  auto document = ReadBvhFile(corpus.paths[1].string());
  ASSERT_TRUE(document.ok());
  const Motion& motion = document->motion;
  int32_t left = motion.skeleton->FindJoint("LeftUpLeg");
  ASSERT_GE(left, 0);
  EXPECT_TRUE(Contains(result.out,
                       "{\"key\":\"walk1\",\"frame_count\":60,\"joint_count\":31,\"frame_time\":"))
      << result.out;
  EXPECT_TRUE(Contains(result.out, "\"joints\":[\"LeftUpLeg\",\"Hips\"]")) << result.out;
  const Quat& q = motion.rotation(3, static_cast<uint32_t>(left));
  std::string first = "{\"index\":3,\"rotations\":[[" + Shortest(q.w) + "," + Shortest(q.x) + "," +
                      Shortest(q.y) + "," + Shortest(q.z) + "]";
  EXPECT_TRUE(Contains(result.out, first)) << first << "\n" << result.out;
  const Vec3& root = motion.translation(4, 0);
  EXPECT_TRUE(Contains(result.out, "\"translations\":{\"Hips\":[" + Shortest(root.x) + "," +
                                       Shortest(root.y) + "," + Shortest(root.z) + "]}"))
      << result.out;
  EXPECT_FALSE(Contains(result.out, "\"index\":5"));
  CommandResult text = RunMocapdb({"get", db, "walk1", "--frames", "0:1"});
  EXPECT_EQ(text.exit_code, 0);
  EXPECT_TRUE(Contains(text.out, "frame 0:")) << text.out;
  EXPECT_EQ(RunMocapdb({"get", db, "walk1", "--joints", "Tail"}).exit_code, 1);
  EXPECT_EQ(RunMocapdb({"get", db, "walk1", "--frames", "5:900"}).exit_code, 1);
  // A malformed --frames is a usage error (2), before the database is read.
  for (const char* bad : {"abc", "1", "a:5", "5:3"}) {
    CommandResult usage = RunMocapdb({"get", db, "walk1", "--frames", bad});
    EXPECT_EQ(usage.exit_code, 2) << bad << ": " << usage.err;
    EXPECT_TRUE(Contains(usage.err, "see 'mocapdb get --help'")) << usage.err;
    EXPECT_EQ(
        RunMocapdb({"export", db, "walk1", (dir / "x.bvh").string(), "--frames", bad}).exit_code, 2)
        << bad;
  }
  CommandResult missing = RunMocapdb({"get", db, "nope"});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_TRUE(Contains(missing.err, "no motion 'nope'")) << missing.err;
}

TEST(DbCommands, GetAtPrintsThePoseAtATimeNearestOrInterpolated) {
  TempDir dir;
  Corpus corpus(dir);
  std::string db = (dir / "db.mocap").string();
  ASSERT_EQ(RunMocapdb({"import", db, corpus.paths[1].string(), "--compress", "zstd"}).exit_code,
            0);
  auto reader = Database::Open(db);
  ASSERT_TRUE(reader.ok());
  auto ref = (*reader)->Find("walk1");
  ASSERT_TRUE(ref.ok());
  auto expect_pose = [&](const std::string& at, SampleRounding rounding, SampleLooping looping,
                         const std::string& index) {
    std::vector<std::string> args = {"get", db, "walk1", "--at", at, "--joints", "Hips", "--json"};
    if (rounding == SampleRounding::kInterpolate) args.push_back("--interpolate");
    if (looping == SampleLooping::kWrap) args.push_back("--wrap");
    CommandResult result = RunMocapdb(args);
    ASSERT_EQ(result.exit_code, 0) << result.err;
    Quat q;
    SampleOptions options;
    options.rounding = rounding;
    options.looping = looping;
    uint32_t hips = 0;
    options.joints = std::span<const uint32_t>(&hips, 1);
    ASSERT_TRUE((*reader)->Sample(*ref, std::stod(at), options, PoseBuffer{{&q, 1}, {}, {}}).ok());
    std::string want = "\"index\":" + index + ",\"time\":" + at + ",\"rotations\":[[" +
                       Shortest(q.w) + "," + Shortest(q.x) + "," + Shortest(q.y) + "," +
                       Shortest(q.z) + "]]";
    EXPECT_TRUE(Contains(result.out, want)) << want << "\n" << result.out;
  };
  const double dt = ref->frame_time();
  auto text = [](double t) {
    char buffer[64];
    auto written = std::to_chars(buffer, buffer + sizeof(buffer), t);
    return std::string(buffer, written.ptr);
  };
  expect_pose(text(3 * dt), SampleRounding::kNearest, SampleLooping::kClamp, "3");
  expect_pose(text(3.4 * dt), SampleRounding::kInterpolate, SampleLooping::kClamp, "3");
  expect_pose(text(59.5 * dt), SampleRounding::kInterpolate, SampleLooping::kWrap, "59");
  expect_pose("-2", SampleRounding::kNearest, SampleLooping::kClamp, "0");
  CommandResult plain = RunMocapdb({"get", db, "walk1", "--at", "0.1", "--interpolate"});
  EXPECT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_TRUE(Contains(plain.out, "time 0.1 s (frame 12):")) << plain.out;
  CommandResult nan = RunMocapdb({"get", db, "walk1", "--at", "nan"});
  EXPECT_EQ(nan.exit_code, 1);
  EXPECT_TRUE(Contains(nan.err, "motion 'walk1': sample time nan s is not a finite number"))
      << nan.err;
  EXPECT_EQ(RunMocapdb({"get", db, "walk1", "--at", "inf"}).exit_code, 1);
  EXPECT_EQ(RunMocapdb({"get", db, "walk1", "--at", "1", "--frames", "0:2"}).exit_code, 2);
  EXPECT_EQ(RunMocapdb({"get", db, "walk1", "--interpolate"}).exit_code, 2);
  EXPECT_EQ(RunMocapdb({"get", db, "walk1", "--at", "soon"}).exit_code, 2);
}

TEST(DbCommands, ExportWritesTheStoredFramesBackAsBvh) {
  TempDir dir;
  Corpus corpus(dir);
  std::string db = (dir / "db.mocap").string();
  ASSERT_EQ(RunMocapdb({"import", db, corpus.paths[2].string(), "--compress", "zstd"}).exit_code,
            0);
  std::string out = (dir / "out.bvh").string();
  CommandResult result = RunMocapdb({"export", db, "walk2", out, "--frames", "10:30"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  auto original = ReadBvhFile(corpus.paths[2].string());
  auto exported = ReadBvhFile(out);
  ASSERT_TRUE(original.ok() && exported.ok()) << exported.status().ToString();
  ASSERT_EQ(exported->motion.frame_count, 20u);
  EXPECT_EQ(exported->motion.frame_time, original->motion.frame_time);
  for (uint32_t f = 0; f < 20; ++f) {
    for (uint32_t j = 0; j < original->motion.joint_count(); ++j) {
      EXPECT_LT(
          GeodesicAngle(exported->motion.rotation(f, j), original->motion.rotation(10 + f, j)),
          1e-5f);
    }
  }
}

TEST(DbCommands, RelayoutRmCompactAndCheckKeepTheData) {
  TempDir dir;
  Corpus corpus(dir);
  std::string db = (dir / "db.mocap").string();
  for (const auto& path : corpus.paths)
    ASSERT_EQ(RunMocapdb({"import", db, path.string()}).exit_code, 0);
  CommandResult before = RunMocapdb({"get", db, "walk1", "--json"});
  CommandResult relayout = RunMocapdb({"relayout", db, "joint-frame:8", "walk1", "walk2"});
  EXPECT_EQ(relayout.exit_code, 0) << relayout.err;
  EXPECT_TRUE(Contains(relayout.out, "2 motions now joint-frame:8"));
  EXPECT_EQ(RunMocapdb({"relayout", db, "frame:4", "--compress", "zstd"}).exit_code, 0);
  EXPECT_TRUE(Contains(RunMocapdb({"list", db}).out, "walk0\t50\t31\tframe:4+zstd:3"));
  EXPECT_EQ(RunMocapdb({"relayout", db, "joint", "absent"}).exit_code, 1);
  EXPECT_EQ(RunMocapdb({"rm", db, "walk0"}).exit_code, 0);
  EXPECT_EQ(RunMocapdb({"rm", db, "walk0"}).exit_code, 1);
  CommandResult compact = RunMocapdb({"compact", db});
  EXPECT_EQ(compact.exit_code, 0) << compact.err;
  EXPECT_TRUE(Contains(compact.out, "compacted")) << compact.out;
  EXPECT_EQ(RunMocapdb({"check", db}).exit_code, 0);
  EXPECT_EQ(RunMocapdb({"get", db, "walk1", "--json"}).out, before.out);
  CommandResult info = RunMocapdb({"info", db});
  EXPECT_TRUE(Contains(info.out, "motions: 2 (130 frames)")) << info.out;
}

TEST(DbCommands, ADamagedDatabaseIsReportedWithOffsetsNeverACrash) {
  TempDir dir;
  Corpus corpus(dir);
  std::string db = (dir / "db.mocap").string();
  ASSERT_EQ(RunMocapdb({"import", db, corpus.paths[0].string()}).exit_code, 0);
  std::string bytes = ReadFileOrDie(db);
  bytes[10000] = static_cast<char>(bytes[10000] ^ 0x55);
  WriteFileOrDie(db, bytes);
  CommandResult check = RunMocapdb({"check", db});
  EXPECT_EQ(check.exit_code, 1);
  EXPECT_TRUE(Contains(check.out, "offset")) << check.out;
  CommandResult get = RunMocapdb({"get", db, "walk0"});
  EXPECT_EQ(get.exit_code, 1);
  EXPECT_TRUE(Contains(get.err, "checksum mismatch")) << get.err;
  EXPECT_EQ(RunMocapdb({"compact", db}).exit_code, 1);
  WriteFileOrDie(dir / "foreign.mocap", std::string(9000, 'x'));
  CommandResult foreign = RunMocapdb({"info", (dir / "foreign.mocap").string()});
  EXPECT_EQ(foreign.exit_code, 1);
  EXPECT_TRUE(Contains(foreign.err, "not a mocapdb database")) << foreign.err;
}

TEST(DbCommands, EverySubcommandHasHelpAndRejectsBadUsage) {
  for (const char* command :
       {"import", "info", "list", "get", "export", "relayout", "rm", "check", "compact"}) {
    CommandResult help = RunMocapdb({command, "--help"});
    EXPECT_EQ(help.exit_code, 0) << command;
    EXPECT_TRUE(Contains(help.out, std::string("usage: mocapdb ") + command)) << command;
    EXPECT_EQ(RunMocapdb({command}).exit_code, 2) << command;
    EXPECT_EQ(RunMocapdb({command, "a", "b", "--no-such-option"}).exit_code, 2) << command;
  }
}

}  // namespace
}  // namespace mocapdb::testing
