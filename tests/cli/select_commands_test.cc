// `mocapdb select` and `mocapdb synthesize` end to end on a generated corpus
// (synth, import, annotate), checked against an independent DTW computed here
// over the frames `mocapdb get --json` returns.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "mocapdb/bvh_reader.h"
#include "tests/cli/strict_json.h"
#include "tests/test_support.h"

namespace mocapdb {
namespace {

using testing::CommandResult;
using testing::Json;
using testing::ParseJson;
using testing::RunMocapdb;
using testing::TempDir;

// --- The independent DTW ----------------------------------------------------

using Pose = std::vector<std::array<double, 4>>;

double Angle(const std::array<double, 4>& a, const std::array<double, 4>& b) {
  // r = a * conj(b); theta = 2 atan2(|vec r|, |w r|).
  double w = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  double x = -a[0] * b[1] + a[1] * b[0] - a[2] * b[3] + a[3] * b[2];
  double y = -a[0] * b[2] + a[1] * b[3] + a[2] * b[0] - a[3] * b[1];
  double z = -a[0] * b[3] - a[1] * b[2] + a[2] * b[1] + a[3] * b[0];
  return 2 * std::atan2(std::sqrt(x * x + y * y + z * z), std::fabs(w));
}

double Dtw(const std::vector<Pose>& q, const std::vector<Pose>& c) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> d(q.size(), std::vector<double>(c.size(), inf));
  for (size_t i = 0; i < q.size(); ++i) {
    for (size_t k = 0; k < c.size(); ++k) {
      double cost = 0;
      for (size_t j = 0; j < q[i].size(); ++j) cost += Angle(q[i][j], c[k][j]);
      double best = i == 0 && k == 0 ? 0 : inf;
      if (i > 0) best = std::min(best, d[i - 1][k]);
      if (k > 0) best = std::min(best, d[i][k - 1]);
      if (i > 0 && k > 0) best = std::min(best, d[i - 1][k - 1]);
      d[i][k] = cost + best;
    }
  }
  return d.back().back();
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) lines.push_back(line);
  }
  return lines;
}

struct Hit {
  std::string key;
  uint32_t start_frame;
  uint32_t end_frame;
};

constexpr uint32_t kFrames = 600;
constexpr const char* kQuery = "Dribble=ForwardD";

class SelectCommands : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    db_ = (*dir_ / "corpus.mocap").string();
    std::string corpus = (*dir_ / "corpus").string();
    CommandResult synth = RunMocapdb(
        {"generate", corpus, "--motions", "6", "--frames", std::to_string(kFrames), "--seed", "3"});
    ASSERT_EQ(synth.exit_code, 0) << synth.err;
    CommandResult import = RunMocapdb({"import", db_, corpus, "--layout", "frame:10"});
    ASSERT_EQ(import.exit_code, 0) << import.err;
    std::vector<std::string> annotate = {"annotate", db_};
    for (const auto& file : testing::FilesUnder(corpus, ".eaf")) annotate.push_back(file.string());
    CommandResult annotated = RunMocapdb(annotate);
    ASSERT_EQ(annotated.exit_code, 0) << annotated.err;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }

  // Rotations of frames [begin, end) of a stored motion, from `get --json`.
  static std::vector<Pose> Frames(const std::string& key, uint32_t begin, uint32_t end) {
    CommandResult get = RunMocapdb(
        {"get", db_, key, "--frames", std::to_string(begin) + ":" + std::to_string(end), "--json"});
    EXPECT_EQ(get.exit_code, 0) << get.err;
    Json json = ParseJson(get.out);
    std::vector<Pose> poses;
    const Json& frames = json.at("frames");
    for (size_t f = 0; f < frames.size(); ++f) {
      Pose pose;
      const Json& rotations = frames.at(f).at("rotations");
      for (size_t j = 0; j < rotations.size(); ++j) {
        pose.push_back({rotations.at(j).at(0).get<double>(), rotations.at(j).at(1).get<double>(),
                        rotations.at(j).at(2).get<double>(), rotations.at(j).at(3).get<double>()});
      }
      poses.push_back(std::move(pose));
    }
    return poses;
  }

  static std::vector<Hit> Hits(const std::string& query) {
    CommandResult result = RunMocapdb({"query", db_, query, "--json"});
    EXPECT_EQ(result.exit_code, 0) << result.err;
    std::vector<Hit> hits;
    for (const std::string& line : Lines(result.out)) {
      Json hit = ParseJson(line);
      hits.push_back({hit.at("key").get<std::string>(),
                      static_cast<uint32_t>(hit.at("start_frame").get<double>()),
                      static_cast<uint32_t>(hit.at("end_frame").get<double>())});
    }
    return hits;
  }

  // The naive distance of every hit of kQuery to the 10 frames before frame 300 of synth_0001.
  static const std::vector<double>& Distances() {
    static const std::vector<double> distances = [] {
      std::vector<Pose> current = Frames("synth_0001", 290, 300);
      std::vector<double> out;
      for (const Hit& hit : Hits(kQuery)) {
        out.push_back(Dtw(
            current, Frames(hit.key, hit.start_frame, std::min(hit.start_frame + 10, kFrames))));
      }
      return out;
    }();
    return distances;
  }

  static Json Select(std::vector<std::string> extra) {
    std::vector<std::string> args = {"select",  db_,    "--after", "synth_0001@300",
                                     "--query", kQuery, "--json"};
    args.insert(args.end(), extra.begin(), extra.end());
    CommandResult result = RunMocapdb(args);
    EXPECT_EQ(result.exit_code, 0) << result.err;
    return ParseJson(result.out);
  }

  static TempDir* dir_;
  static std::string db_;
};

TempDir* SelectCommands::dir_ = nullptr;
std::string SelectCommands::db_;

TEST_F(SelectCommands, FirstIsTheFirstCandidateInQueryOrderUnderTheThreshold) {
  const std::vector<Hit> hits = Hits(kQuery);
  const std::vector<double>& distances = Distances();
  ASSERT_GE(hits.size(), 6u);
  std::vector<double> sorted = distances;
  std::sort(sorted.begin(), sorted.end());
  for (size_t rank : {size_t{0}, size_t{2}, sorted.size() / 2}) {
    double threshold = (sorted[rank] + sorted[rank + 1]) / 2;
    size_t expected = 0;
    while (!(distances[expected] < threshold)) ++expected;
    Json chosen = Select({"--threshold", std::to_string(threshold)});
    EXPECT_EQ(chosen.at("key").get<std::string>(), hits[expected].key) << "threshold " << threshold;
    EXPECT_EQ(chosen.at("start_frame").get<double>(), hits[expected].start_frame);
    EXPECT_EQ(chosen.at("end_frame").get<double>(), hits[expected].end_frame);
    EXPECT_NEAR(chosen.at("distance").get<double>(), distances[expected],
                distances[expected] * 1e-5);
    EXPECT_EQ(chosen.at("iterations").get<double>(), expected + 1);
    for (const char* part : {"query", "dtw", "get"}) {
      EXPECT_GE(chosen.at("time_us").at(part).get<double>(), 0.0) << part;
    }
  }
}

TEST_F(SelectCommands, BestReturnsTheTrueMinimum) {
  const std::vector<Hit> hits = Hits(kQuery);
  const std::vector<double>& distances = Distances();
  size_t argmin = std::min_element(distances.begin(), distances.end()) - distances.begin();
  Json best = Select({"--pick", "best"});
  EXPECT_EQ(best.at("key").get<std::string>(), hits[argmin].key);
  EXPECT_EQ(best.at("start_frame").get<double>(), hits[argmin].start_frame);
  EXPECT_NEAR(best.at("distance").get<double>(), distances[argmin], distances[argmin] * 1e-5);
  EXPECT_EQ(best.at("iterations").get<double>(), hits.size());
}

TEST_F(SelectCommands, KBestListsTheKNearestInOrder) {
  std::vector<double> sorted = Distances();
  std::sort(sorted.begin(), sorted.end());
  Json three = Select({"--pick", "k=3"});
  ASSERT_EQ(three.at("choices").size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(three.at("choices").at(i).at("distance").get<double>(), sorted[i],
                sorted[i] * 1e-5);
  }
}

TEST_F(SelectCommands, ABandAndABudgetAreAccepted) {
  Json banded = Select({"--pick", "best", "--band", "2"});
  EXPECT_GE(banded.at("distance").get<double>(),
            Select({"--pick", "best"}).at("distance").get<double>());
  Json hurried = Select({"--pick", "best", "--budget-us", "100000000"});
  EXPECT_FALSE(hurried.at("budget_exhausted").get<bool>());
}

TEST_F(SelectCommands, NoCandidateUnderTheThresholdExitsOne) {
  CommandResult result = RunMocapdb(
      {"select", db_, "--after", "synth_0001", "--query", kQuery, "--threshold", "0", "--json"});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_TRUE(ParseJson(result.out).at("key").is_null());
}

TEST_F(SelectCommands, BadInputGetsAClearMessage) {
  auto run = [](std::vector<std::string> args) {
    args.insert(args.begin(), {"select", db_});
    return RunMocapdb(args);
  };
  CommandResult unknown = run({"--after", "nope", "--query", kQuery});
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_NE(unknown.err.find("nope"), std::string::npos) << unknown.err;
  CommandResult bad_query = run({"--after", "synth_0001", "--query", "Dribble=ForwardX"});
  EXPECT_EQ(bad_query.exit_code, 1);
  EXPECT_NE(bad_query.err.find("ForwardX"), std::string::npos) << bad_query.err;
  EXPECT_EQ(run({"--after", "synth_0001@0", "--query", kQuery}).exit_code, 1);
  EXPECT_EQ(run({"--after", "synth_0001@601", "--query", kQuery}).exit_code, 1);
  EXPECT_EQ(run({"--after", "synth_0001", "--query", kQuery, "--pick", "k=0"}).exit_code, 2);
  EXPECT_EQ(run({"--after", "synth_0001", "--query", kQuery, "--window", "0"}).exit_code, 2);
  EXPECT_EQ(run({"--query", kQuery}).exit_code, 2);
  EXPECT_EQ(
      RunMocapdb({"select", (*dir_ / "missing.mocap").string(), "--after", "a", "--query", kQuery})
          .exit_code,
      1);
}

TEST_F(SelectCommands, SynthesizeWritesAValidBvhWithContinuousRootMotion) {
  const std::string out = (*dir_ / "synthesized.bvh").string();
  CommandResult result =
      RunMocapdb({"synthesize", db_, "--start", "synth_0002", "--queries", "Dribble=ForwardD",
                  "Action=Walk", "Dribble=StillD", "--out", out, "--threshold", "20", "--json"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  Json report = ParseJson(result.out);
  ASSERT_EQ(report.at("steps").size(), 3u);
  auto document = ReadBvhFile(out);
  ASSERT_TRUE(document.ok()) << document.status().ToString();
  const Motion& motion = document->motion;
  EXPECT_EQ(motion.frame_count, report.at("frame_count").get<double>());
  EXPECT_EQ(motion.joint_count(), 31u);
  auto step = [&](uint32_t f) {
    Vec3 a = motion.RootPosition(f - 1), b = motion.RootPosition(f);
    return std::hypot(double{a.x} - b.x, double{a.y} - b.y, double{a.z} - b.z);
  };
  double largest_inside = 0.0;
  for (uint32_t f = 1; f < kFrames; ++f) largest_inside = std::max(largest_inside, step(f));
  for (size_t i = 0; i < 3; ++i) {
    uint32_t join =
        static_cast<uint32_t>(report.at("steps").at(i).at("output").at(0).get<double>());
    EXPECT_LE(step(join), 1.5 * largest_inside + 1e-3) << "a jump at the join at frame " << join;
  }
}

TEST_F(SelectCommands, SynthesizeRejectsBadArguments) {
  EXPECT_EQ(RunMocapdb({"synthesize", db_, "--start", "synth_0001", "--out", "x.bvh"}).exit_code,
            2);
  CommandResult unknown = RunMocapdb({"synthesize", db_, "--start", "nope", "--queries", kQuery,
                                      "--out", (*dir_ / "x.bvh").string()});
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_FALSE(std::filesystem::exists(*dir_ / "x.bvh"));
}

TEST(SelectHelp, BothCommandsDescribeTheirOptions) {
  CommandResult select = RunMocapdb({"select", "--help"});
  EXPECT_EQ(select.exit_code, 0);
  EXPECT_NE(select.out.find("--budget-us"), std::string::npos);
  CommandResult synthesize = RunMocapdb({"synthesize", "--help"});
  EXPECT_EQ(synthesize.exit_code, 0);
  EXPECT_NE(synthesize.out.find("--crossfade"), std::string::npos);
}

}  // namespace
}  // namespace mocapdb
