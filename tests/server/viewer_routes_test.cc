// What the viewer's animator tools ask of the API (issue 28): /api/match with
// `group` counts a run of neighbouring frames of one motion once, and
// /api/select leaves out the current motion's own segment unless asked.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "server/catalog.h"
#include "server/match_grouping.h"
#include "server/routes.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

TEST(MatchGrouping, KeepsTheBestOfEachRunAndCountsRunsOfOtherMotionsApart) {
  const auto at = [](std::string_view key, uint32_t frame, float cost) {
    PoseMatch match;
    match.key = key;
    match.frame = frame;
    match.cost = cost;
    return match;
  };
  const std::vector<PoseMatch> ranked = {at("a", 100, 1.0f), at("a", 101, 1.1f), at("b", 101, 1.2f),
                                         at("a", 99, 1.3f),  at("a", 111, 1.4f), at("a", 112, 1.5f),
                                         at("b", 300, 1.6f)};
  const std::vector<PoseMatch> grouped = server::internal::GroupNeighbours(ranked, 10, 3);
  ASSERT_EQ(grouped.size(), 3u);
  EXPECT_EQ(grouped[0].key, "a");
  EXPECT_EQ(grouped[0].frame, 100u);
  EXPECT_EQ(grouped[1].key, "b");
  EXPECT_EQ(grouped[1].frame, 101u);
  EXPECT_EQ(grouped[2].key, "a");  // 11 frames from a@100: a run of its own
  EXPECT_EQ(grouped[2].frame, 111u);
  EXPECT_EQ(server::internal::GroupNeighbours(ranked, 0, 10).size(), ranked.size());
}

class ViewerRoutes : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const std::string corpus = (*dir_ / "corpus").string();
    db_ = (*dir_ / "m.mocap").string();
    std::vector<std::vector<std::string>> steps = {
        {"generate", corpus, "--motions", "3", "--frames", "600", "--seed", "5"},
        {"import", db_, corpus},
        {"annotate", db_, corpus + "/synth_0001.eaf", corpus + "/synth_0002.eaf",
         corpus + "/synth_0003.eaf"}};
    for (const auto& step : steps) {
      CommandResult result = RunMocapdb(step);
      ASSERT_EQ(result.exit_code, 0) << step[0] << ": " << result.err;
    }
  }
  static void TearDownTestSuite() { delete dir_; }

  // The JSON body of a GET that must succeed.
  static nlohmann::json Get(server::Catalog& catalog, const std::string& target) {
    server::Response response = server::Route(catalog, server::ServerLimits{}, "GET", target);
    EXPECT_EQ(response.status, 200u) << target << ": " << response.body;
    nlohmann::json json = nlohmann::json::parse(response.body, nullptr, /*allow_exceptions=*/false);
    EXPECT_FALSE(json.is_discarded()) << target << ": not JSON: " << response.body;
    return json;
  }

  static TempDir* dir_;
  static std::string db_;
};
TempDir* ViewerRoutes::dir_ = nullptr;
std::string ViewerRoutes::db_;

struct Place {
  std::string key;
  double frame;
  double cost;
};

std::vector<Place> MatchesOf(const nlohmann::json& body) {
  std::vector<Place> places;
  for (const nlohmann::json& match : body.at("matches")) {
    places.push_back({match.at("key").get<std::string>(), match.at("frame").get<double>(),
                      match.at("cost").get<double>()});
  }
  return places;
}

TEST_F(ViewerRoutes, GroupedMatchesAreTheBestOfEachRunOfNeighbouringFrames) {
  auto catalog = server::Catalog::Open(db_);
  ASSERT_TRUE(catalog.ok()) << catalog.status().ToString();
  const std::vector<Place> all =
      MatchesOf(Get(**catalog, "/api/match?after=synth_0001%40100&k=100"));
  const nlohmann::json body = Get(**catalog, "/api/match?after=synth_0001%40100&k=5&group=15");
  const std::vector<Place> grouped = MatchesOf(body);
  ASSERT_EQ(grouped.size(), 5u);
  ASSERT_TRUE(body.contains("group"));
  EXPECT_EQ(body.at("group").get<double>(), 15);
  EXPECT_EQ(grouped[0].key, all[0].key);
  EXPECT_EQ(grouped[0].frame, all[0].frame);
  for (size_t i = 0; i < grouped.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      EXPECT_FALSE(grouped[i].key == grouped[j].key &&
                   std::fabs(grouped[i].frame - grouped[j].frame) <= 15)
          << grouped[i].key << "@" << grouped[i].frame << " is in the run of @" << grouped[j].frame;
    }
  }
  // Every ungrouped match as good as the last group's is a group or in the run of a better one.
  for (const Place& match : all) {
    if (match.cost > grouped.back().cost) break;
    bool counted = false;
    for (const Place& group : grouped) {
      counted |= group.key == match.key && std::fabs(group.frame - match.frame) <= 15 &&
                 group.cost <= match.cost;
    }
    EXPECT_TRUE(counted) << match.key << "@" << match.frame << " is neither a group nor in one";
  }
  server::Response too_wide = server::Route(**catalog, server::ServerLimits{}, "GET",
                                            "/api/match?after=synth_0001%40100&group=101");
  EXPECT_EQ(too_wide.status, 400u);
  EXPECT_NE(too_wide.body.find("group 101: at most 100"), std::string::npos) << too_wide.body;
}

TEST_F(ViewerRoutes, SelectionLeavesOutTheMotionsOwnSegmentUnlessAsked) {
  auto catalog = server::Catalog::Open(db_);
  ASSERT_TRUE(catalog.ok()) << catalog.status().ToString();
  const std::string select = "/api/select?after=synth_0001%40204&mode=best&q=Dribble%3DForwardD";
  const nlohmann::json own = Get(**catalog, select + "&include_own=1");
  ASSERT_EQ(own.at("key").get<std::string>(), "synth_0001");
  // The motion continuing itself: a hit overlapping [194, 214).
  ASSERT_LT(own.at("start_frame").get<double>(), 214);
  ASSERT_GT(own.at("end_frame").get<double>(), 194);
  const nlohmann::json other = Get(**catalog, select);
  ASSERT_TRUE(other.at("key").is_string());
  EXPECT_FALSE(other.at("key").get<std::string>() == "synth_0001" &&
               other.at("start_frame").get<double>() < 214 &&
               other.at("end_frame").get<double>() > 194)
      << other.at("key").get<std::string>() << " [" << other.at("start_frame").get<double>() << ", "
      << other.at("end_frame").get<double>() << ")";
  EXPECT_GT(other.at("distance").get<double>(), own.at("distance").get<double>());
  server::Response bad =
      server::Route(**catalog, server::ServerLimits{}, "GET", select + "&include_own=yes");
  EXPECT_EQ(bad.status, 400u);
  EXPECT_NE(bad.body.find("include_own 'yes': expected 0 or 1"), std::string::npos) << bad.body;
}

TEST_F(ViewerRoutes, ExportOfAOneFileFormatIsTheExportCommandsFile) {
  auto catalog = server::Catalog::Open(db_);
  ASSERT_TRUE(catalog.ok()) << catalog.status().ToString();
  const server::ServerLimits limits;
  for (const char* format : {"glb", "npz", "csv"}) {
    const std::string file = (*dir_ / (std::string("whole.") + format)).string();
    ASSERT_EQ(RunMocapdb({"export", db_, "synth_0002", file, "--unit", "cm"}).exit_code, 0)
        << format;
    server::Response served =
        server::Route(**catalog, limits, "GET",
                      std::string("/api/export?key=synth_0002&unit=cm&format=") + format);
    ASSERT_EQ(served.status, 200u) << format << ": " << served.body;
    EXPECT_EQ(served.body, ReadFileOrDie(file)) << format;
  }
  server::Response bad_unit =
      server::Route(**catalog, limits, "GET", "/api/export?key=synth_0002&format=glb&unit=parsec");
  EXPECT_EQ(bad_unit.status, 400u) << bad_unit.body;
}

TEST_F(ViewerRoutes, ExportIsTheExportCommandsBvhAndOtherFormatsAreRefusedNamingThem) {
  auto catalog = server::Catalog::Open(db_);
  ASSERT_TRUE(catalog.ok()) << catalog.status().ToString();
  const server::ServerLimits limits;
  const std::string whole = (*dir_ / "whole.bvh").string();
  const std::string part = (*dir_ / "part.bvh").string();
  ASSERT_EQ(RunMocapdb({"export", db_, "synth_0002", whole}).exit_code, 0);
  ASSERT_EQ(RunMocapdb({"export", db_, "synth_0002", part, "--frames", "10:70"}).exit_code, 0);

  server::Response all = server::Route(**catalog, limits, "GET", "/api/export?key=synth_0002");
  ASSERT_EQ(all.status, 200u) << all.body;
  EXPECT_EQ(all.body, ReadFileOrDie(whole));
  bool named = false;
  for (const auto& [name, value] : all.headers) {
    named |= name == "Content-Disposition" && value == "attachment; filename=\"synth_0002.bvh\"";
  }
  EXPECT_TRUE(named);
  server::Response some = server::Route(**catalog, limits, "GET",
                                        "/api/export?key=synth_0002&format=bvh&start=10&end=70");
  ASSERT_EQ(some.status, 200u) << some.body;
  EXPECT_EQ(some.body, ReadFileOrDie(part));

  server::Response gltf =
      server::Route(**catalog, limits, "GET", "/api/export?key=synth_0002&format=gltf");
  EXPECT_EQ(gltf.status, 400u);
  EXPECT_NE(gltf.body.find("format 'gltf': expected one of bvh, glb, npz, csv"), std::string::npos)
      << gltf.body;
  server::Response past =
      server::Route(**catalog, limits, "GET", "/api/export?key=synth_0002&start=10&end=601");
  EXPECT_EQ(past.status, 400u);
  EXPECT_NE(past.body.find("frames 10:601 of synth_0002: it has 600 frames"), std::string::npos)
      << past.body;
  EXPECT_EQ(server::Route(**catalog, limits, "GET", "/api/export?key=nope").status, 404u);
  EXPECT_EQ(server::Route(**catalog, limits, "GET", "/api/export").status, 400u);
}

}  // namespace
}  // namespace mocapdb::testing
