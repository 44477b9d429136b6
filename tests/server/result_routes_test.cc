// `serve --result`: a synthesized BVH and its transitions sidecar (made by the
// real `mocapdb synthesize`) served beside the database: /api/results gives the
// sidecar's segments and transitions, /api/skeleton and /api/frames the BVH's
// skeleton and poses; a result that does not parse or disagrees with its
// sidecar is refused naming the file.
#include <gtest/gtest.h>

#include <cstring>

#include "mocapdb/bvh_reader.h"
#include "server/catalog.h"
#include "server/routes.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

class ResultRoutes : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const std::string corpus = (*dir_ / "corpus").string();
    db_ = (*dir_ / "m.mocap").string();
    bvh_ = (*dir_ / "out.bvh").string();
    path_bvh_ = (*dir_ / "path.bvh").string();
    std::vector<std::vector<std::string>> steps = {
        {"generate", corpus, "--motions", "3", "--frames", "400", "--seed", "4"},
        {"import", db_, corpus},
        {"annotate", db_, corpus + "/synth_0001.eaf", corpus + "/synth_0002.eaf",
         corpus + "/synth_0003.eaf"},
        {"synthesize", db_, "--start", "synth_0001", "--queries", "Dribble=ForwardD",
         "Dribble=ForwardD", "--out", bvh_},
        {"synthesize", db_, "--start", "synth_0001", "--path", "0,0 30,0 30,20", "--max-frames",
         "500", "--out", path_bvh_}};
    for (const auto& step : steps) {
      CommandResult result = RunMocapdb(step);
      ASSERT_EQ(result.exit_code, 0) << step[0] << ": " << result.err;
    }
  }
  static void TearDownTestSuite() { delete dir_; }

  static TempDir* dir_;
  static std::string db_, bvh_, path_bvh_;
};
TempDir* ResultRoutes::dir_ = nullptr;
std::string ResultRoutes::db_, ResultRoutes::bvh_, ResultRoutes::path_bvh_;

TEST_F(ResultRoutes, TheSidecarsSegmentsAndTheBvhsFramesAreServed) {
  auto catalog = server::Catalog::Open(db_);
  ASSERT_TRUE(catalog.ok()) << catalog.status().ToString();
  ASSERT_TRUE((*catalog)->AddResult(bvh_).ok());
  const server::ServerLimits limits;
  server::Response list = server::Route(**catalog, limits, "GET", "/api/results");
  ASSERT_EQ(list.status, 200u) << list.body;
  auto bvh = ReadBvhFile(bvh_);
  ASSERT_TRUE(bvh.ok());
  const std::string sidecar = ReadFileOrDie(bvh_ + ".transitions.json");
  EXPECT_NE(list.body.find("{\"results\":[{\"name\":\"out.bvh\",\"frame_count\":" +
                           std::to_string(bvh->motion.frame_count) + ",\"joint_count\":31,"),
            std::string::npos)
      << list.body;
  EXPECT_NE(list.body.find("\"mode\":\"queries\",\"segments\":[{\"output_start\":0,"
                           "\"output_end\":400,\"key\":\"synth_0001\",\"source_start\":0,"
                           "\"source_end\":400},{\"output_start\":400,"),
            std::string::npos)
      << list.body;
  EXPECT_NE(list.body.find("\"transitions\":[400,"), std::string::npos) << list.body;
  EXPECT_NE(sidecar.find("\"transitions\":[400,"), std::string::npos) << sidecar;

  server::Response skeleton =
      server::Route(**catalog, limits, "GET", "/api/skeleton?result=out.bvh");
  ASSERT_EQ(skeleton.status, 200u) << skeleton.body;
  EXPECT_EQ(skeleton.body.rfind("{\"key\":\"out.bvh\",\"frame_count\":", 0), 0u);
  server::Response frames =
      server::Route(**catalog, limits, "GET", "/api/frames?result=out.bvh&start=10&end=12");
  ASSERT_EQ(frames.status, 200u) << frames.body;
  ASSERT_EQ(frames.body.size(), 2 * (3 + 4 * 31) * sizeof(float));
  float w = 0;
  std::memcpy(&w, frames.body.data() + 3 * sizeof(float), sizeof w);
  EXPECT_EQ(w, bvh->motion.rotation(10, 0).w);

  EXPECT_EQ(server::Route(**catalog, limits, "GET", "/api/frames?result=nope.bvh").status, 404u);
  EXPECT_EQ(
      server::Route(**catalog, limits, "GET", "/api/skeleton?result=out.bvh&key=synth_0001").status,
      400u);
  EXPECT_EQ(server::Route(**catalog, limits, "GET", "/api/frames?result=out.bvh&end=99999").status,
            400u);
}

TEST_F(ResultRoutes, APathResultHasItsPathAndTheRootsErrorAsEvaluateMeasuresIt) {
  auto catalog = server::Catalog::Open(db_);
  ASSERT_TRUE(catalog.ok()) << catalog.status().ToString();
  ASSERT_TRUE((*catalog)->AddResult(bvh_).ok());
  ASSERT_TRUE((*catalog)->AddResult(path_bvh_).ok());
  server::Response list = server::Route(**catalog, server::ServerLimits{}, "GET", "/api/results");
  ASSERT_EQ(list.status, 200u) << list.body;
  CommandResult evaluated = RunMocapdb({"evaluate", path_bvh_, "--json"});
  ASSERT_EQ(evaluated.exit_code, 0) << evaluated.err;
  const size_t error_at = evaluated.out.find("\"path_error\":");
  ASSERT_NE(error_at, std::string::npos) << evaluated.out;
  const std::string error =
      evaluated.out.substr(error_at, evaluated.out.find('}', error_at) - error_at + 1);
  EXPECT_NE(list.body.find("\"path\":[[0,0],[30,0],[30,20]]," + error), std::string::npos)
      << list.body << "\nwant " << error;
  // The queries-mode result has neither.
  EXPECT_NE(list.body.find("\"path\":null,\"path_error\":null"), std::string::npos) << list.body;
}

TEST_F(ResultRoutes, AResultThatCannotBeShownIsRefusedNamingTheFile) {
  auto catalog = server::Catalog::Open(db_);
  ASSERT_TRUE(catalog.ok());
  ASSERT_TRUE((*catalog)->AddResult(bvh_).ok());
  Status twice = (*catalog)->AddResult(bvh_);
  EXPECT_NE(twice.message().find("a result named 'out.bvh' is already served"),
            std::string_view::npos)
      << twice.message();

  const std::string bare = (*dir_ / "bare.bvh").string();
  WriteFileOrDie(bare, ReadFileOrDie(bvh_));
  Status no_sidecar = (*catalog)->AddResult(bare);
  EXPECT_FALSE(no_sidecar.ok());
  EXPECT_NE(no_sidecar.message().find("bare.bvh.transitions.json"), std::string_view::npos)
      << no_sidecar.message();

  // A sound sidecar beside another BVH (a 400-frame source motion).
  WriteFileOrDie(bare, ReadFileOrDie(*dir_ / "corpus" / "synth_0002.bvh"));
  WriteFileOrDie(bare + ".transitions.json", ReadFileOrDie(bvh_ + ".transitions.json"));
  Status disagrees = (*catalog)->AddResult(bare);
  EXPECT_NE(disagrees.message().find("bare.bvh.transitions.json: frame_count "),
            std::string_view::npos)
      << disagrees.message();
  EXPECT_NE(disagrees.message().find("bare.bvh has 400 frames"), std::string_view::npos)
      << disagrees.message();

  // A path that is no path (one point).
  const std::string pointless = (*dir_ / "pointless.bvh").string();
  WriteFileOrDie(pointless, ReadFileOrDie(path_bvh_));
  std::string sidecar = ReadFileOrDie(path_bvh_ + ".transitions.json");
  const size_t path_at = sidecar.find("\"path\":");
  ASSERT_NE(path_at, std::string::npos) << sidecar;
  sidecar = sidecar.substr(0, path_at) + "\"path\": [[1, 2]]}\n";
  WriteFileOrDie(pointless + ".transitions.json", sidecar);
  Status no_path = (*catalog)->AddResult(pointless);
  EXPECT_NE(no_path.message().find("pointless.bvh.transitions.json: path"), std::string_view::npos)
      << no_path.message();

  const std::string broken = (*dir_ / "broken.bvh").string();
  WriteFileOrDie(broken, "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n");
  Status bad_bvh = (*catalog)->AddResult(broken);
  EXPECT_NE(bad_bvh.message().find("broken.bvh:5:1: expected 3 numbers after OFFSET"),
            std::string_view::npos)
      << bad_bvh.message();
}

}  // namespace
}  // namespace mocapdb::testing
