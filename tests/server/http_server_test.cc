// The HTTP API of spec/http.md against a real server on a loopback port the
// system chooses, on a generated corpus imported and annotated by the real
// command: every endpoint, the same JSON as the command's --json, and hostile
// requests (traversal, huge and many headers, slow clients, malformed
// requests and queries, damage).
#include "server/http_server.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include "mocapdb/database.h"
#include "mocapdb/kinematics.h"
#include "server/assets.h"
#include "server/catalog.h"
#include "tests/server/http_client_support.h"
#include "tests/server/running_server_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

using namespace std::chrono_literals;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

class ServerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    db_ = new std::filesystem::path(*dir_ / "motions.mocap");
    MakeDatabase(dir_->path(), *db_);
    server_ = new RunningServer(*db_);
  }
  static void TearDownTestSuite() {
    delete server_;
    delete db_;
    delete dir_;
  }
  static uint16_t port() { return server_->port(); }

  static TempDir* dir_;
  static std::filesystem::path* db_;
  static RunningServer* server_;
};
TempDir* ServerTest::dir_ = nullptr;
std::filesystem::path* ServerTest::db_ = nullptr;
RunningServer* ServerTest::server_ = nullptr;

TEST_F(ServerTest, MotionListHasEveryKeySortedWithItsCounts) {
  HttpReply reply = HttpGet(port(), "/api/motions");
  ASSERT_EQ(reply.status, 200u) << reply.body;
  EXPECT_EQ(reply.content_type, "application/json");
  for (const char* key : {"synth_0001", "synth_0002", "synth_0003", "synth_0004"}) {
    EXPECT_NE(reply.body.find(std::string("{\"key\":\"") + key +
                              "\",\"frame_count\":240,"
                              "\"joint_count\":31,"),
              std::string::npos)
        << key << " in " << reply.body;
  }
  EXPECT_LT(reply.body.find("synth_0001"), reply.body.find("synth_0004"));
}

TEST_F(ServerTest, SkeletonIsTheJointsOfInspectJsonPlusEndSites) {
  HttpReply reply = HttpGet(port(), "/api/skeleton?key=synth_0002");
  ASSERT_EQ(reply.status, 200u) << reply.body;
  CommandResult inspect =
      RunMocapdb({"inspect", (dir_->path() / "corpus/synth_0002.bvh").string(), "--json"});
  ASSERT_EQ(inspect.exit_code, 0) << inspect.err;
  const size_t joints = inspect.out.find("\"joints\":");
  ASSERT_NE(joints, std::string::npos);
  const std::string inspect_joints =
      inspect.out.substr(joints, inspect.out.rfind(']') + 1 - joints);
  EXPECT_NE(reply.body.find(inspect_joints), std::string::npos) << reply.body;
  EXPECT_NE(reply.body.find("\"end_sites\":[{\"parent\":"), std::string::npos);
  EXPECT_NE(reply.body.find("\"frame_time\":0.008333333333333333"), std::string::npos);
}

TEST_F(ServerTest, PhasesOfAMotionAreItsSegmentsPerChannel) {
  HttpReply reply = HttpGet(port(), "/api/phases?key=synth_0003");
  ASSERT_EQ(reply.status, 200u) << reply.body;
  for (const char* channel : {"Action", "Dribble", "Hand"}) {
    EXPECT_NE(reply.body.find(std::string("{\"name\":\"") + channel + "\",\"segments\":[{"),
              std::string::npos)
        << channel << " in " << reply.body;
  }
  // Every Dribble phase of the motion appears as a segment: as many as the
  // command counts for this key.
  CommandResult phases = RunMocapdb({"phases", db_->string(), "synth_0003", "--json"});
  ASSERT_EQ(phases.exit_code, 0) << phases.err;
  HttpReply channels = HttpGet(port(), "/api/channels?key=synth_0003");
  EXPECT_EQ(channels.body + "\n", phases.out);
  size_t segments = 0;
  for (size_t at = 0; (at = reply.body.find("\"value\":", at)) != std::string::npos; ++at)
    ++segments;
  size_t counted = 0;
  for (size_t at = 0; (at = phases.out.find("\":", at)) != std::string::npos; ++at) {
    const char next = phases.out[at + 2];
    if (next >= '0' && next <= '9') counted += std::stoul(phases.out.substr(at + 2));
  }
  EXPECT_GT(segments, 3u);
  EXPECT_EQ(segments, counted);
}

TEST_F(ServerTest, PhasesOfAnUnknownKeyAre404AsOnEveryOtherRoute) {
  HttpReply unknown = HttpGet(port(), "/api/phases?key=NOSUCH");
  EXPECT_EQ(unknown.status, 404u) << unknown.body;
  EXPECT_NE(unknown.body.find("NOSUCH"), std::string::npos) << unknown.body;
}

TEST_F(ServerTest, ChannelsAreThePhasesCommandsJson) {
  CommandResult phases = RunMocapdb({"phases", db_->string(), "--json"});
  ASSERT_EQ(phases.exit_code, 0) << phases.err;
  HttpReply reply = HttpGet(port(), "/api/channels");
  ASSERT_EQ(reply.status, 200u);
  EXPECT_EQ(reply.body + "\n", phases.out);
  EXPECT_EQ(HttpGet(port(), "/api/channels?key=nope").status, 404u);
}

TEST_F(ServerTest, QueryHitsAreTheQueryCommandsJsonLines) {
  const std::string expr = "Dribble=ForwardD & Hand=Rhand";
  CommandResult command = RunMocapdb({"query", db_->string(), expr, "--json"});
  ASSERT_EQ(command.exit_code, 0) << command.err;
  const std::vector<std::string> lines = Lines(command.out);
  ASSERT_FALSE(lines.empty());
  std::string expected =
      "{\"count\":" + std::to_string(lines.size()) + ",\"truncated\":false,\"hits\":[";
  for (size_t i = 0; i < lines.size(); ++i) expected += (i ? "," : "") + lines[i];
  expected += "]}";
  HttpReply reply = HttpGet(port(), "/api/query?q=" + UrlEncode(expr));
  ASSERT_EQ(reply.status, 200u) << reply.body;
  EXPECT_EQ(reply.body, expected);

  HttpReply limited = HttpGet(port(), "/api/query?limit=1&q=" + UrlEncode(expr));
  const std::string limited_start =
      "{\"count\":1,\"truncated\":" + std::string(lines.size() > 1 ? "true" : "false") +
      ",\"hits\":[" + lines[0] + "]}";
  EXPECT_EQ(limited.body, limited_start);
}

TEST_F(ServerTest, BadQueryIs400WithTheCommandsMessageAndColumn) {
  CommandResult command = RunMocapdb({"query", db_->string(), "Dribble=ForwardX"});
  ASSERT_EQ(command.exit_code, 1);
  HttpReply reply = HttpGet(port(), "/api/query?q=" + UrlEncode("Dribble=ForwardX"));
  EXPECT_EQ(reply.status, 400u);
  EXPECT_NE(reply.body.find("query:1:9: unknown value 'ForwardX' on channel 'Dribble'; did you "
                            "mean 'ForwardD'?\\n  Dribble=ForwardX\\n          ^"),
            std::string::npos)
      << reply.body;
  EXPECT_NE(command.err.find("query:1:9: unknown value 'ForwardX'"), std::string::npos);
  for (const char* bad : {"(", "Dribble=", "&&", "ForwardD then[<=x] StillD"}) {
    HttpReply malformed = HttpGet(port(), "/api/query?q=" + UrlEncode(bad));
    EXPECT_EQ(malformed.status, 400u) << bad << ": " << malformed.body;
    EXPECT_NE(malformed.body.find("query:1:"), std::string::npos) << malformed.body;
  }
  EXPECT_EQ(HttpGet(port(), "/api/query").status, 400u);
  EXPECT_EQ(HttpGet(port(), "/api/query?q=ForwardD&limit=x").status, 400u);
}

TEST_F(ServerTest, SelectIsTheSelectCommandsJson) {
  CommandResult command = RunMocapdb({"select", db_->string(), "--after", "synth_0001@120",
                                      "--query", "Dribble=ForwardD", "--pick", "best", "--json"});
  ASSERT_EQ(command.exit_code, 0) << command.err;
  // include_own=1: the command, unlike the page's default, keeps the motion's own segment.
  HttpReply reply =
      HttpGet(port(), "/api/select?after=synth_0001%40120&mode=best&include_own=1&q=" +
                          UrlEncode("Dribble=ForwardD"));
  ASSERT_EQ(reply.status, 200u) << reply.body;
  // Identical up to the measured times.
  const size_t times = command.out.find("\"time_us\"");
  ASSERT_NE(times, std::string::npos);
  EXPECT_EQ(reply.body.substr(0, times), command.out.substr(0, times));
  EXPECT_NE(reply.body.find("\"distance\":"), std::string::npos);

  HttpReply bad_window = HttpGet(port(), "/api/select?after=synth_0001&q=ForwardD&window=0");
  EXPECT_EQ(bad_window.status, 400u);
  EXPECT_NE(bad_window.body.find("--window must be between 1 and 1000 frames"), std::string::npos);
  EXPECT_EQ(HttpGet(port(), "/api/select?after=nope&q=ForwardD").status, 404u);
  EXPECT_EQ(HttpGet(port(), "/api/select?after=synth_0001").status, 400u);
  EXPECT_EQ(HttpGet(port(), "/api/select?after=synth_0001&q=Nope%3DX").status, 400u);
}

// spec/http.md, "Renamed": query=, pick= and budget= are the command's names;
// q=, mode= and budget_us= still read the same.
TEST_F(ServerTest, TheOldParameterNamesReadAsTheNewOnes) {
  const std::string query = UrlEncode("Dribble=ForwardD");
  HttpReply hits = HttpGet(port(), "/api/query?query=" + query);
  ASSERT_EQ(hits.status, 200u) << hits.body;
  EXPECT_EQ(HttpGet(port(), "/api/query?q=" + query).body, hits.body);
  EXPECT_NE(HttpGet(port(), "/api/query").body.find("the parameter 'query'"), std::string::npos);

  const std::string select = "/api/select?after=synth_0001%40120&include_own=1&query=" + query;
  HttpReply picked = HttpGet(port(), select + "&pick=best");
  ASSERT_EQ(picked.status, 200u) << picked.body;
  HttpReply old =
      HttpGet(port(), "/api/select?after=synth_0001%40120&include_own=1&mode=best&q=" + query +
                          "&budget_us=1000000000");
  ASSERT_EQ(old.status, 200u) << old.body;
  const size_t times = picked.body.find("\"time_us\"");
  EXPECT_EQ(old.body.substr(0, times), picked.body.substr(0, times));

  CommandResult command = RunMocapdb({"select", db_->string(), "--after", "synth_0001@120",
                                      "--query", "Dribble=ForwardD", "--k", "3", "--json"});
  ASSERT_EQ(command.exit_code, 0) << command.err;
  HttpReply three = HttpGet(port(), select + "&k=3&budget=1000s");
  ASSERT_EQ(three.status, 200u) << three.body;
  const size_t command_times = command.out.find("\"time_us\"");
  EXPECT_EQ(three.body.substr(0, command_times), command.out.substr(0, command_times));
  HttpReply no_unit = HttpGet(port(), select + "&budget=5");
  EXPECT_EQ(no_unit.status, 400u);
  EXPECT_NE(no_unit.body.find("--budget '5': expected a duration with its unit"), std::string::npos)
      << no_unit.body;
}

TEST_F(ServerTest, MatchTakesABudgetWithItsUnit) {
  HttpReply ample = HttpGet(port(), "/api/match?after=synth_0001%4060&k=2&budget=1.5s");
  ASSERT_EQ(ample.status, 200u) << ample.body;
  EXPECT_NE(ample.body.find("\"budget_exhausted\":false"), std::string::npos) << ample.body;
  HttpReply none = HttpGet(port(), "/api/match?after=synth_0001%4060&k=2&budget=0us");
  EXPECT_NE(none.body.find("\"budget_exhausted\":true"), std::string::npos) << none.body;
  HttpReply no_unit = HttpGet(port(), "/api/match?after=synth_0001%4060&budget=500");
  EXPECT_EQ(no_unit.status, 400u);
  EXPECT_NE(no_unit.body.find("budget '500': expected a duration"), std::string::npos)
      << no_unit.body;
}

TEST_F(ServerTest, MatchIsTheMatchCommandsJson) {
  CommandResult command = RunMocapdb({"match", db_->string(), "--after", "synth_0001@60", "--query",
                                      "Dribble=ForwardD", "--k", "4", "--json"});
  ASSERT_EQ(command.exit_code, 0) << command.err;
  HttpReply reply = HttpGet(
      port(), "/api/match?after=synth_0001%4060&k=4&query=" + UrlEncode("Dribble=ForwardD"));
  ASSERT_EQ(reply.status, 200u) << reply.body;
  EXPECT_EQ(reply.content_type, "application/json");
  // The same matches, in the same order, as the command finds.
  const size_t times = command.out.find("\"time_us\"");
  ASSERT_NE(times, std::string::npos);
  EXPECT_EQ(reply.body.substr(0, times), command.out.substr(0, times));
  size_t matches = 0;
  for (size_t at = reply.body.find("\"segment\":{\"index\":"); at != std::string::npos;
       at = reply.body.find("\"segment\":{\"index\":", at + 1)) {
    ++matches;
  }
  EXPECT_EQ(matches, 4u) << reply.body;
  EXPECT_NE(reply.body.find("\"time_us\":{\"search\":"), std::string::npos) << reply.body;
  EXPECT_NE(reply.body.find("\"budget_exhausted\":false"), std::string::npos) << reply.body;

  // Without a query every frame is a candidate and no match names a segment;
  // the frames near the current one are left out.
  HttpReply all = HttpGet(port(), "/api/match?after=synth_0002%4030&k=3&exclude_near=5");
  ASSERT_EQ(all.status, 200u) << all.body;
  EXPECT_NE(all.body.find("\"segment\":null"), std::string::npos) << all.body;
  for (int frame = 25; frame <= 35; ++frame) {
    EXPECT_EQ(all.body.find("{\"key\":\"synth_0002\",\"frame\":" + std::to_string(frame) + ","),
              std::string::npos)
        << frame << " in " << all.body;
  }
}

TEST_F(ServerTest, FeaturesSayWhichFramesCanBeMatched) {
  // 240 frames at 120 fps: the default schema samples 1 s ahead, so 120 frames are complete.
  HttpReply reply = HttpGet(port(), "/api/features?key=synth_0003");
  ASSERT_EQ(reply.status, 200u) << reply.body;
  EXPECT_EQ(reply.body,
            "{\"key\":\"synth_0003\",\"features\":{\"dimensions\":27,\"first_complete\":0,"
            "\"complete_count\":120}}");
  EXPECT_EQ(HttpGet(port(), "/api/match?after=synth_0003%40119&k=1").status, 200u);
  EXPECT_EQ(HttpGet(port(), "/api/match?after=synth_0003%40120&k=1").status, 400u);
  EXPECT_EQ(HttpGet(port(), "/api/features?key=nope").status, 404u);
  EXPECT_EQ(HttpGet(port(), "/api/features").status, 400u);
}

TEST_F(ServerTest, BadMatchParametersAre4xxNamingTheParameter) {
  struct Case {
    const char* target;
    unsigned status;
    const char* message;
  };
  const Case cases[] = {
      {"/api/match", 400, "'after' (KEY@FRAME) is required"},
      {"/api/match?after=synth_0001", 400, "expected KEY@FRAME"},
      {"/api/match?after=nope%4010", 404, "nope"},
      {"/api/match?after=synth_0001%4010&k=0", 400, "k 0: must be at least 1"},
      {"/api/match?after=synth_0001%4010&k=101", 400, "k 101: at most 100"},
      {"/api/match?after=synth_0001%4010&k=x", 400, "k"},
      {"/api/match?after=synth_0001%4010&bias=nan%3F", 400, "bias"},
      // Parsed, but not a cost: null or -1e30 costs before.
      {"/api/match?after=synth_0001%4010&bias=nan", 400, "finite number from -1e6 to 1e6, not nan"},
      {"/api/match?after=synth_0001%4010&bias=inf", 400, "finite number from -1e6 to 1e6, not inf"},
      {"/api/match?after=synth_0001%4010&bias=-1e30", 400, "from -1e6 to 1e6"},
      {"/api/match?after=synth_0001%4010&query=Nope%3DX", 400, "Nope"},
      {"/api/match?after=synth_0001%4010&query=%28", 400, "query:1:"},
      // 240 frames at 120 fps: frames whose future samples lie past the end are incomplete.
      {"/api/match?after=synth_0001%40230", 400, "is incomplete"},
  };
  for (const Case& c : cases) {
    HttpReply reply = HttpGet(port(), c.target);
    EXPECT_EQ(reply.status, c.status) << c.target << ": " << reply.body;
    EXPECT_NE(reply.body.find(c.message), std::string::npos) << c.target << ": " << reply.body;
  }
}

TEST(ServerMatch, ADatabaseWithoutFeaturesIs404SayingSoAndABigBudgetIsCut) {
  TempDir dir;
  const std::filesystem::path db = dir / "motions.mocap";
  const std::filesystem::path corpus = dir / "corpus";
  RunOrFail({"generate", corpus.string(), "--motions", "2", "--frames", "240", "--seed", "5"});
  RunOrFail({"import", db.string(), corpus.string(), "--no-features"});
  RunningServer server(db);
  HttpReply none = HttpGet(server.port(), "/api/match?after=synth_0001%4010");
  EXPECT_EQ(none.status, 404u) << none.body;
  EXPECT_NE(none.body.find("no features (run mocapdb features"), std::string::npos) << none.body;
  HttpReply features = HttpGet(server.port(), "/api/features?key=synth_0001");
  EXPECT_EQ(features.status, 200u) << features.body;
  EXPECT_NE(features.body.find("\"features\":null,\"reason\":\""), std::string::npos)
      << features.body;
  // Features computed by another process are found from the next request on.
  RunOrFail({"features", db.string()});
  HttpReply found =
      HttpGet(server.port(), "/api/match?after=synth_0001%4010&k=2&budget_us=99999999999");
  EXPECT_EQ(found.status, 200u) << found.body;
  EXPECT_NE(found.body.find("\"key\":\"synth_000"), std::string::npos) << found.body;
}

TEST_F(ServerTest, FramesAreFloat32RootThenQuaternionsPerFrame) {
  HttpReply reply = HttpGet(port(), "/api/frames?key=synth_0004&start=10&end=30");
  ASSERT_EQ(reply.status, 200u) << reply.body;
  EXPECT_EQ(reply.content_type, "application/octet-stream");
  EXPECT_EQ(reply.message["X-Mocapdb-Frames"], "10:30");
  EXPECT_EQ(reply.message["X-Mocapdb-Joints"], "31");
  const size_t floats_per_frame = 3 + 4 * 31;
  ASSERT_EQ(reply.body.size(), 20 * floats_per_frame * sizeof(float));

  auto db = Database::Open(db_->string());
  ASSERT_TRUE(db.ok());
  auto motion = (*db)->Find("synth_0004");
  ASSERT_TRUE(motion.ok());
  std::vector<Quat> rotations(20 * 31);
  std::vector<Vec3> root(20);
  GetRequest request;
  request.frames = {10, 30};
  ASSERT_TRUE((*db)->Get(*motion, request, {rotations, root, {}}).ok());
  std::vector<float> floats(reply.body.size() / sizeof(float));
  std::memcpy(floats.data(), reply.body.data(), reply.body.size());
  for (size_t f = 0; f < 20; ++f) {
    const float* frame = &floats[f * floats_per_frame];
    EXPECT_EQ(frame[0], root[f].x);
    EXPECT_EQ(frame[1], root[f].y);
    EXPECT_EQ(frame[2], root[f].z);
    for (size_t j = 0; j < 31; ++j) {
      const Quat& q = rotations[f * 31 + j];
      ASSERT_EQ(frame[3 + 4 * j], q.w);
      ASSERT_EQ(frame[4 + 4 * j], q.x);
      ASSERT_EQ(frame[5 + 4 * j], q.y);
      ASSERT_EQ(frame[6 + 4 * j], q.z);
    }
  }
  EXPECT_EQ(HttpGet(port(), "/api/frames?key=synth_0004").body.size(),
            240 * floats_per_frame * sizeof(float));
  EXPECT_EQ(HttpGet(port(), "/api/frames?key=synth_0004&start=200&end=241").status, 400u);
  EXPECT_EQ(HttpGet(port(), "/api/frames?key=synth_0004&start=30&end=10").status, 400u);
  EXPECT_EQ(HttpGet(port(), "/api/frames?key=synth_0004&start=-1").status, 400u);
  EXPECT_EQ(HttpGet(port(), "/api/frames?key=nope").status, 404u);
  EXPECT_EQ(HttpGet(port(), "/api/frames").status, 400u);
}

TEST_F(ServerTest, FramesWithPositionsAppendEachJointsWorldPosition) {
  HttpReply reply = HttpGet(port(), "/api/frames?key=synth_0004&start=5&end=9&positions=1");
  ASSERT_EQ(reply.status, 200u) << reply.body;
  EXPECT_EQ(reply.message["X-Mocapdb-Positions"], "1");
  const size_t floats_per_frame = 3 + 7 * 31;
  ASSERT_EQ(reply.body.size(), 4 * floats_per_frame * sizeof(float));
  HttpReply plain = HttpGet(port(), "/api/frames?key=synth_0004&start=5&end=9");
  auto db = Database::Open(db_->string());
  ASSERT_TRUE(db.ok());
  auto motion = (*db)->Find("synth_0004");
  ASSERT_TRUE(motion.ok());
  std::vector<Vec3> positions(4 * 31);
  ASSERT_TRUE(ComputeWorldPoses(**db, *motion, {{5, 9}, {}}, {positions, {}}).ok());
  for (size_t f = 0; f < 4; ++f) {
    const char* frame = reply.body.data() + f * floats_per_frame * sizeof(float);
    const size_t rotation_bytes = (3 + 4 * 31) * sizeof(float);
    EXPECT_EQ(std::string(frame, rotation_bytes),
              plain.body.substr(f * rotation_bytes, rotation_bytes));
    std::vector<Vec3> world(31);
    std::memcpy(world.data(), frame + rotation_bytes, 31 * sizeof(Vec3));
    for (size_t j = 0; j < 31; ++j) ASSERT_EQ(world[j], positions[f * 31 + j]) << f << " " << j;
  }
  EXPECT_EQ(HttpGet(port(), "/api/frames?key=synth_0004&positions=yes").status, 400u);
}

TEST_F(ServerTest, EveryAssetIsServedWithItsTypeAndTheRootIsThePage) {
  ASSERT_GE(server::Assets().size(), 5u);
  for (const server::Asset& asset : server::Assets()) {
    HttpReply reply = HttpGet(port(), std::string(asset.path));
    EXPECT_EQ(reply.status, 200u) << asset.path;
    EXPECT_EQ(reply.content_type, asset.content_type) << asset.path;
    EXPECT_EQ(reply.body, asset.bytes) << asset.path;
  }
  HttpReply page = HttpGet(port(), "/");
  EXPECT_NE(page.body.find("<script type=\"module\" src=\"/app.js\">"), std::string::npos);
  EXPECT_EQ(page.message["Content-Security-Policy"], "default-src 'self'");
  HttpReply three = HttpGet(port(), "/vendor/three/build/three.module.js");
  EXPECT_NE(three.body.find("REVISION = '111'"), std::string::npos);
  HttpReply head = HttpGet(port(), "/app.js", "HEAD");
  EXPECT_EQ(head.status, 200u);
  EXPECT_TRUE(head.body.empty());
  EXPECT_EQ(head.message[boost::beast::http::field::content_length],
            std::to_string(server::FindAsset("/app.js")->bytes.size()));
}

TEST_F(ServerTest, NoPathReachesTheFileSystem) {
  for (const char* target : {"/../../../../etc/passwd", "/%2e%2e/%2e%2e/%2e%2e/etc/passwd",
                             "/etc/passwd", "/vendor/three/../../../../../../etc/passwd",
                             "/vendor/three/build/", "/..%2f..%2f..%2fetc%2fpasswd", "//etc/passwd",
                             "/app.js/../../../etc/passwd", "/api/../../etc/passwd",
                             "/CMakeLists.txt", "/web/app.js", "/api/frames/../../etc/passwd"}) {
    HttpReply reply = HttpGet(port(), target);
    EXPECT_EQ(reply.status, 404u) << target << ": " << reply.body;
    EXPECT_EQ(reply.body.find("root:"), std::string::npos) << target;
  }
  EXPECT_EQ(HttpGet(port(), "/app.js%00.png").status, 400u);
  EXPECT_EQ(HttpGet(port(), "/%zz").status, 400u);
  bool closed = false;
  const std::string reply =
      RawExchange(port(), "GET ../../etc/passwd HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n", 2s, &closed);
  EXPECT_EQ(reply.substr(0, 12), "HTTP/1.1 400") << reply;
  EXPECT_EQ(reply.find("root:"), std::string::npos);
}

TEST_F(ServerTest, OnlyGetAndHeadAreServed) {
  HttpReply post = HttpGet(port(), "/api/motions", "POST");
  EXPECT_EQ(post.status, 405u);
  EXPECT_EQ(post.message["Allow"], "GET, HEAD");
  EXPECT_EQ(HttpGet(port(), "/api/motions", "DELETE").status, 405u);
  bool closed = false;
  const std::string reply = RawExchange(
      port(), "POST /api/motions HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 100000\r\n\r\n", 2s,
      &closed);
  EXPECT_EQ(reply.substr(0, 12), "HTTP/1.1 413") << reply;
  EXPECT_TRUE(closed);
}

TEST_F(ServerTest, HugeOrManyHeadersAre431AndClose) {
  bool closed = false;
  std::string huge =
      "GET /api/motions HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Big: " + std::string(20000, 'a') +
      "\r\n\r\n";
  std::string reply = RawExchange(port(), huge, 2s, &closed);
  EXPECT_EQ(reply.substr(0, 12), "HTTP/1.1 431") << reply.substr(0, 200);
  EXPECT_TRUE(closed);

  std::string many = "GET /api/motions HTTP/1.1\r\nHost: 127.0.0.1\r\n";
  for (int i = 0; i < 100; ++i) many += "X-H" + std::to_string(i) + ": 1\r\n";
  many += "\r\n";
  reply = RawExchange(port(), many, 2s, &closed);
  EXPECT_EQ(reply.substr(0, 12), "HTTP/1.1 431") << reply.substr(0, 200);
  EXPECT_NE(reply.find("more than 64 header fields"), std::string::npos);
  EXPECT_TRUE(closed);
}

TEST_F(ServerTest, MalformedRequestsAre400) {
  for (const char* bytes :
       {"BLAH\r\n\r\n", "GET / HTTP/9.9\r\n\r\n", "GET / HTTP/1.1\r\nNo colon\r\n\r\n",
        "GET / HTTP/1.1\r\nContent-Length: x\r\n\r\n"}) {
    bool closed = false;
    const std::string reply = RawExchange(port(), bytes, 2s, &closed);
    EXPECT_EQ(reply.substr(0, 12), "HTTP/1.1 400") << bytes << " -> " << reply;
    EXPECT_TRUE(closed) << bytes;
  }
}

TEST_F(ServerTest, SlowClientsAreDisconnectedAndDoNotHoldOthers) {
  // Half a request line, then silence: the server closes after its read
  // timeout (400 ms here) while it serves another client meanwhile.
  std::thread slow([&] {
    bool closed = false;
    RawExchange(port(), "GET /api/motions HTTP/1.1\r\nHost:", 5s, &closed);
    EXPECT_TRUE(closed) << "a silent client is disconnected";
  });
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(HttpGet(port(), "/api/motions").status, 200u);
  slow.join();
  // A connection that sends nothing at all is closed the same way.
  bool closed = false;
  RawExchange(port(), "", 5s, &closed);
  EXPECT_TRUE(closed);
}

TEST_F(ServerTest, KeepAliveServesSeveralRequestsOnOneConnection) {
  bool closed = false;
  const std::string reply = RawExchange(port(),
                                        "GET /api/motions HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\nGET "
                                        "/api/channels HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n",
                                        2s, &closed);
  size_t responses = 0;
  for (size_t at = 0; (at = reply.find("HTTP/1.1 200", at)) != std::string::npos; ++at) ++responses;
  EXPECT_EQ(responses, 2u) << reply;
}

TEST(ServerFollow, AMotionImportedByAnotherProcessAppears) {
  TempDir dir;
  const std::filesystem::path db = dir / "motions.mocap";
  MakeDatabase(dir.path(), db);
  RunningServer server(db);
  EXPECT_EQ(HttpGet(server.port(), "/api/motions").body.find("added"), std::string::npos);
  std::filesystem::copy(dir / "corpus/synth_0002.bvh", dir / "added.bvh");
  RunOrFail({"import", db.string(), (dir / "added.bvh").string()});
  HttpReply after = HttpGet(server.port(), "/api/motions");
  EXPECT_NE(after.body.find("{\"key\":\"added\""), std::string::npos) << after.body;
  EXPECT_EQ(HttpGet(server.port(), "/api/skeleton?key=added").status, 200u);
  // Annotations added later reach the phase index too.
  std::filesystem::copy(dir / "corpus/synth_0002.eaf", dir / "added.eaf");
  RunOrFail({"annotate", db.string(), (dir / "added.eaf").string()});
  HttpReply hits = HttpGet(server.port(), "/api/query?q=" + UrlEncode("ForwardD & key=added"));
  EXPECT_EQ(hits.status, 200u) << hits.body;
  EXPECT_NE(hits.body.find("\"key\":\"added\""), std::string::npos) << hits.body;
}

TEST(ServerDamage, ADamagedMotionIs500NamingTheStructureAndOthersAreServed) {
  TempDir dir;
  const std::filesystem::path db = dir / "motions.mocap";
  MakeDatabase(dir.path(), db);
  // Find the bytes of one motion's first joint column and flip one of them.
  std::string victim_bytes;
  {
    auto opened = Database::Open(db.string());
    ASSERT_TRUE(opened.ok());
    auto motion = (*opened)->Find("synth_0003");
    ASSERT_TRUE(motion.ok());
    auto view = (*opened)->Rotations(*motion, 1, {0, 16});
    ASSERT_TRUE(view.ok()) << view.status().ToString();
    victim_bytes.assign(reinterpret_cast<const char*>(&(*view)[0]), 16 * sizeof(Quat));
  }
  std::string file = ReadFileOrDie(db);
  const size_t at = file.find(victim_bytes);
  ASSERT_NE(at, std::string::npos);
  ASSERT_EQ(file.find(victim_bytes, at + 1), std::string::npos);
  file[at + 37] ^= 0x5a;
  WriteFileOrDie(db, file);

  RunningServer server(db);
  HttpReply damaged = HttpGet(server.port(), "/api/frames?key=synth_0003");
  EXPECT_EQ(damaged.status, 500u) << damaged.body;
  EXPECT_NE(damaged.body.find("checksum"), std::string::npos) << damaged.body;
  EXPECT_NE(damaged.body.find("offset"), std::string::npos) << damaged.body;
  std::printf("the damaged motion's error: %s\n", damaged.body.c_str());
  for (const char* key : {"synth_0001", "synth_0002", "synth_0004"}) {
    EXPECT_EQ(HttpGet(server.port(), std::string("/api/frames?key=") + key).status, 200u) << key;
  }
  EXPECT_EQ(HttpGet(server.port(), "/api/motions").status, 200u);
}

}  // namespace
}  // namespace mocapdb::testing
