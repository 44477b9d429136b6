// Damage and budgets as the HTTP API reports them (spec/http.md, "Errors"):
// a rejected newer superblock is said on every response, damaged key bytes
// and a damaged current window are 500 naming the structure (not 404, not
// another distance), and a query over the server's budget is 422, not 500.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "format/file_format.h"
#include "mocapdb/database.h"
#include "tests/server/http_client_support.h"
#include "tests/server/running_server_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

namespace ff = file_format;

bool Has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(ServerDamageRoutes, ARejectedNewerSuperblockIsSaidOnEveryResponse) {
  TempDir dir;
  const std::filesystem::path db = dir / "motions.mocap";
  MakeDatabase(dir.path(), db);
  std::string bytes = ReadFileOrDie(db);
  ff::Superblock slots[2];
  std::memcpy(&slots[0], bytes.data(), sizeof(ff::Superblock));
  std::memcpy(&slots[1], bytes.data() + ff::kSuperblockSlotSize, sizeof(ff::Superblock));
  const uint64_t newest = std::max(slots[0].generation, slots[1].generation);
  bytes[(newest % 2) * ff::kSuperblockSlotSize + 90] ^= 4;
  WriteFileOrDie(db, bytes);

  RunningServer server(db);
  HttpReply motions = HttpGet(server.port(), "/api/motions");
  EXPECT_EQ(motions.status, 200u) << motions.body;
  EXPECT_TRUE(Has(motions.body, "\"rejected_newer_state\":[\"")) << motions.body;
  EXPECT_TRUE(Has(motions.body, "generation " + std::to_string(newest) + " is lost"))
      << motions.body;
  for (const char* target : {"/api/motions", "/api/skeleton?key=synth_0001", "/api/channels"}) {
    HttpReply reply = HttpGet(server.port(), target);
    EXPECT_EQ(reply.message["X-Mocapdb-Rejected-Newer-State"], "1") << target;
  }
}

TEST(ServerDamageRoutes, DamagedKeyBytesAre500NamingTheEntryAndItsHitsDamaged) {
  TempDir dir;
  const std::filesystem::path db = dir / "motions.mocap";
  MakeDatabase(dir.path(), db);
  std::string bytes = ReadFileOrDie(db);
  const size_t at = bytes.find("synth_0003");  // the motion's own copy comes first
  ASSERT_NE(at, std::string::npos);
  bytes[at + 3] ^= 1;
  WriteFileOrDie(db, bytes);

  RunningServer server(db);
  HttpReply frames = HttpGet(server.port(), "/api/frames?key=synth_0003");
  EXPECT_EQ(frames.status, 500u) << frames.body;
  EXPECT_TRUE(Has(frames.body, "motion entry") && Has(frames.body, "key bytes")) << frames.body;
  HttpReply hits = HttpGet(server.port(), "/api/query?q=ForwardD%20%26%20key%3Dsynth_0003");
  EXPECT_EQ(hits.status, 200u) << hits.body;
  EXPECT_TRUE(Has(hits.body, "\"damaged\":true")) << hits.body;
  EXPECT_FALSE(Has(hits.body, "\"damaged\":false")) << hits.body;
}

TEST(ServerDamageRoutes, ADamagedCurrentWindowIs500NotAnotherDistance) {
  TempDir dir;
  const std::filesystem::path db = dir / "motions.mocap";
  MakeDatabase(dir.path(), db);
  std::string last_frames;
  {
    auto opened = Database::Open(db.string());
    ASSERT_TRUE(opened.ok());
    auto motion = (*opened)->Find("synth_0002");
    ASSERT_TRUE(motion.ok());
    auto view = (*opened)->Rotations(*motion, 1, {232, 240});
    ASSERT_TRUE(view.ok()) << view.status().ToString();
    last_frames.assign(reinterpret_cast<const char*>(&(*view)[0]), 8 * sizeof(Quat));
  }
  std::string bytes = ReadFileOrDie(db);
  const size_t at = bytes.find(last_frames);
  ASSERT_NE(at, std::string::npos);
  bytes[at + 4] ^= 1;  // the lowest mantissa bit of one float
  WriteFileOrDie(db, bytes);

  RunningServer server(db);
  HttpReply select = HttpGet(server.port(), "/api/select?after=synth_0002&q=ForwardD");
  EXPECT_EQ(select.status, 500u) << select.body;
  EXPECT_TRUE(Has(select.body, "checksum")) << select.body;
}

TEST(ServerDamageRoutes, AQueryOverTheServersBudgetIs422) {
  TempDir dir;
  const std::filesystem::path db = dir / "motions.mocap";
  MakeDatabase(dir.path(), db);
  server::ServerOptions options;
  options.limits.max_query_time = std::chrono::milliseconds(0);
  options.limits.max_query_memory_bytes = 1;  // every hit is over it
  RunningServer server(db, options);
  for (const char* target : {"/api/query?q=ForwardD", "/api/select?after=synth_0001&q=ForwardD",
                             "/api/match?after=synth_0001%4010&query=ForwardD"}) {
    HttpReply reply = HttpGet(server.port(), target);
    EXPECT_EQ(reply.status, 422u) << target << ": " << reply.body;
    EXPECT_TRUE(Has(reply.body, "memory budget")) << reply.body;
  }
}

}  // namespace
}  // namespace mocapdb::testing
