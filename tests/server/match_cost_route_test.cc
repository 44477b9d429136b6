// /api/match explains each match's cost (spec/http.md, spec/features.md 6.2):
// every match carries cost_parts, the continuing frame its bias.
#include <gtest/gtest.h>

#include "server/catalog.h"
#include "server/routes.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(MatchCostRoute, EveryMatchHasItsCostPartsAndTheContinuationItsBias) {
  TempDir dir;
  const std::string corpus = (dir / "corpus").string();
  const std::string db = (dir / "m.mocap").string();
  ASSERT_EQ(RunMocapdb({"generate", corpus, "--motions", "2", "--frames", "300"}).exit_code, 0);
  ASSERT_EQ(RunMocapdb({"import", db, corpus}).exit_code, 0);
  auto catalog = server::Catalog::Open(db);
  ASSERT_TRUE(catalog.ok()) << catalog.status().ToString();
  server::Response reply =
      server::Route(**catalog, server::ServerLimits{}, "GET",
                    "/api/match?after=synth_0001%40100&k=3&exclude_near=0&bias=0.5");
  ASSERT_EQ(reply.status, 200u) << reply.body;
  EXPECT_EQ(Count(reply.body, "\"cost_parts\":{\"features\":[{\"feature\":\"left_foot_position\","),
            3u)
      << reply.body;
  EXPECT_NE(reply.body.find("{\"key\":\"synth_0001\",\"frame\":101,"), std::string::npos)
      << reply.body;
  EXPECT_EQ(Count(reply.body, "\"continuation_bias\":-0.5,"), 1u) << reply.body;
  EXPECT_EQ(Count(reply.body, "\"continuation_bias\":0,"), 2u) << reply.body;
}

}  // namespace
}  // namespace mocapdb::testing
