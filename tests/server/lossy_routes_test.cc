// A lossy motion over HTTP (spec/http.md): /api/motions says "+lossy" with its
// bound and measured error (null for a motion stored exactly), and its frames
// and exports are served decoded.
#include <gtest/gtest.h>

#include <string>

#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/database.h"
#include "tests/server/http_client_support.h"
#include "tests/server/running_server_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(ServerLossyRoutes, MotionListShowsTheBoundAndFramesAreServedDecoded) {
  TempDir dir;
  const std::filesystem::path path = dir / "lossy.mocap";
  {
    auto db = Database::Open(path.string(), {.read_only = false, .create_if_missing = true});
    ASSERT_TRUE(db.ok());
    const Motion motion = synth::GenerateMotion(synth::CmuLikeSkeleton(), 40, 2);
    Layout lossy;
    lossy.lossy.skeleton_metres_per_unit = 0.0254 / 0.45;
    ASSERT_TRUE(ParseCompression("lossy:0.05cm", &lossy).ok());
    ASSERT_TRUE((*db)->Put("coded", motion, lossy).ok());
    ASSERT_TRUE((*db)->Put("exact", motion, Layout{}).ok());
    ASSERT_TRUE((*db)->Commit().ok());
  }
  RunningServer server(path);
  HttpReply motions = HttpGet(server.port(), "/api/motions");
  ASSERT_EQ(motions.status, 200u) << motions.body;
  EXPECT_TRUE(Contains(motions.body, "\"key\":\"coded\"")) << motions.body;
  EXPECT_TRUE(Contains(motions.body, "\"layout\":\"full+lossy\",\"lossy\":{\"bound\":"))
      << motions.body;
  EXPECT_TRUE(Contains(motions.body, "\"layout\":\"full\",\"lossy\":null")) << motions.body;
  HttpReply frames = HttpGet(server.port(), "/api/frames?key=coded&start=10&end=12");
  EXPECT_EQ(frames.status, 200u) << frames.body;
  HttpReply exported = HttpGet(server.port(), "/api/export?key=coded&format=bvh");
  EXPECT_EQ(exported.status, 200u) << exported.body.substr(0, 200);
  EXPECT_TRUE(Contains(exported.body, "HIERARCHY"));
}

}  // namespace
}  // namespace mocapdb::testing
