// The BaseX baseline of basex_query_bench, against a real BaseX server: the
// client protocol (login, commands, prepared queries, the server's errors) and
// PhaseXQuery, whose results must equal mocapdb's on documents written to hit
// the edges (names XQuery and XML must escape, touching intervals, points,
// unaligned order of time slots). Skipped, with the reason, when no BaseX
// server can start (scripts/install-deps --bench installs one; CI does).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "bench/baselines/basex_server.h"
#include "bench/baselines/basex_session.h"
#include "bench/baselines/phase_xquery.h"
#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/annotation_import.h"
#include "mocapdb/database.h"
#include "mocapdb/phase_index.h"
#include "mocapdb/phase_query.h"
#include "tests/test_support.h"

namespace mocapdb::bench {
namespace {

using ::mocapdb::testing::TempDir;
using ::mocapdb::testing::WriteFileOrDie;

// One server for the whole binary: the JVM takes seconds to start.
class BaseXEnvironment {
 public:
  static BaseXEnvironment& Get() {
    static BaseXEnvironment environment;
    return environment;
  }
  const BaseXServer* server() const { return server_.get(); }
  const Status& status() const { return status_; }

 private:
  BaseXEnvironment() {
    auto server = BaseXServer::Start(home_.path() / "basex");
    if (server.ok()) {
      server_ = std::move(*server);
    } else {
      status_ = server.status();
    }
  }
  TempDir home_;
  std::unique_ptr<BaseXServer> server_;
  Status status_;
};

// Without a server the tests skip, unless $MOCAPDB_REQUIRE_BASEX is set (CI's
// BaseX block installs one and must not pass by skipping).
#define REQUIRE_BASEX(server)                                                             \
  const BaseXServer* server = BaseXEnvironment::Get().server();                           \
  if (server == nullptr) {                                                                \
    if (std::getenv("MOCAPDB_REQUIRE_BASEX") != nullptr) {                                \
      FAIL() << "MOCAPDB_REQUIRE_BASEX is set and no BaseX server could start: "          \
             << BaseXEnvironment::Get().status().ToString();                              \
    }                                                                                     \
    GTEST_SKIP() << "no BaseX server could start (scripts/install-deps --bench installs " \
                    "basex and a Java runtime): "                                         \
                 << BaseXEnvironment::Get().status().ToString();                          \
  }

std::unique_ptr<BaseXSession> Connect(const BaseXServer& server) {
  auto session = server.Connect();
  EXPECT_TRUE(session.ok()) << session.status().ToString();
  return session.ok() ? std::move(*session) : nullptr;
}

TEST(BaseXSession, RunsCommandsAndPreparedQueries) {
  REQUIRE_BASEX(server);
  std::unique_ptr<BaseXSession> session = Connect(*server);
  ASSERT_NE(session, nullptr);
  auto sum = session->Command("XQUERY 40 + 2");
  ASSERT_TRUE(sum.ok()) << sum.status().ToString();
  EXPECT_EQ(*sum, "42");

  auto id = session->Prepare("string-join((1 to 3) ! string(. * 10), ',')");
  ASSERT_TRUE(id.ok()) << id.status().ToString();
  for (int run = 0; run < 3; ++run) {
    std::string result = "stale";
    ASSERT_TRUE(session->Execute(*id, &result).ok());
    EXPECT_EQ(result, "10,20,30");
  }
  EXPECT_TRUE(session->CloseQuery(*id).ok());
}

// A result far larger than the client's 64 KiB read buffer, with bytes the
// protocol escapes (none appear in UTF-8 text, so a long multi-byte string).
TEST(BaseXSession, ReadsResultsLargerThanItsBuffer) {
  REQUIRE_BASEX(server);
  std::unique_ptr<BaseXSession> session = Connect(*server);
  ASSERT_NE(session, nullptr);
  auto text = session->Command("XQUERY string-join((1 to 100000) ! 'é', '')");
  ASSERT_TRUE(text.ok()) << text.status().ToString();
  ASSERT_EQ(text->size(), 200000u);  // 'é' is two bytes in UTF-8
  EXPECT_EQ(text->substr(0, 4), "éé");
}

TEST(BaseXSession, ServerErrorsComeBackAsStatusAndTheSessionGoesOn) {
  REQUIRE_BASEX(server);
  std::unique_ptr<BaseXSession> session = Connect(*server);
  ASSERT_NE(session, nullptr);
  auto broken = session->Command("XQUERY 1 +");
  ASSERT_FALSE(broken.ok());
  EXPECT_NE(broken.status().message().find("XPST0003"), std::string::npos)
      << broken.status().ToString();

  auto id = session->Prepare("error(xs:QName('mocapdb'), 'refused on purpose')");
  ASSERT_TRUE(id.ok()) << id.status().ToString();
  std::string result;
  const Status executed = session->Execute(*id, &result);
  ASSERT_FALSE(executed.ok());
  EXPECT_NE(executed.message().find("refused on purpose"), std::string::npos)
      << executed.ToString();

  auto after = session->Command("XQUERY 'still here'");
  ASSERT_TRUE(after.ok()) << after.status().ToString();
  EXPECT_EQ(*after, "still here");
}

TEST(BaseXSession, AWrongPasswordIsRefused) {
  REQUIRE_BASEX(server);
  auto session = BaseXSession::Connect(server->port(), BaseXServer::kUser, "not-the-password");
  ASSERT_FALSE(session.ok());
  EXPECT_NE(session.status().message().find("BaseX"), std::string::npos)
      << session.status().ToString();
}

TEST(BaseXSession, NoServerOnThePortIsAnIOErrorNamingIt) {
  // Port 1 on loopback: privileged, and nothing of this machine listens there.
  auto session = BaseXSession::Connect(1, "admin", "admin");
  ASSERT_FALSE(session.ok());
  EXPECT_NE(session.status().message().find("127.0.0.1:1"), std::string::npos)
      << session.status().ToString();
}

// --- PhaseXQuery against mocapdb ---------------------------------------------------------------

struct Phase {
  const char* channel;
  const char* value;
  int start_ms;
  int end_ms;
};

// An ELAN document of `phases`, its time slots listed in reverse (ELAN only
// requires the ids to match; TIME_ORDER's order is not the time order).
std::string ElanDocument(const std::vector<Phase>& phases) {
  std::string slots, tiers;
  for (size_t i = phases.size(); i-- > 0;) {
    slots += "<TIME_SLOT TIME_SLOT_ID=\"ts" + std::to_string(2 * i + 2) + "\" TIME_VALUE=\"" +
             std::to_string(phases[i].end_ms) + "\"/>\n";
    slots += "<TIME_SLOT TIME_SLOT_ID=\"ts" + std::to_string(2 * i + 1) + "\" TIME_VALUE=\"" +
             std::to_string(phases[i].start_ms) + "\"/>\n";
  }
  std::vector<std::string> channels;
  for (const Phase& phase : phases) {
    if (std::find(channels.begin(), channels.end(), phase.channel) == channels.end()) {
      channels.push_back(phase.channel);
    }
  }
  for (const std::string& channel : channels) {
    tiers +=
        "<TIER LINGUISTIC_TYPE_REF=\"default\" TIER_ID=\"" + synth::EscapeXml(channel) + "\">\n";
    for (size_t i = 0; i < phases.size(); ++i) {
      if (phases[i].channel != channel) continue;
      tiers += "<ANNOTATION><ALIGNABLE_ANNOTATION ANNOTATION_ID=\"a" + std::to_string(i + 1) +
               "\" TIME_SLOT_REF1=\"ts" + std::to_string(2 * i + 1) + "\" TIME_SLOT_REF2=\"ts" +
               std::to_string(2 * i + 2) + "\"><ANNOTATION_VALUE>" +
               synth::EscapeXml(phases[i].value) + "</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION>" +
               "</ANNOTATION>\n";
    }
    tiers += "</TIER>\n";
  }
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<ANNOTATION_DOCUMENT AUTHOR=\"\" FORMAT=\"3.0\" VERSION=\"3.0\">\n"
         "<HEADER MEDIA_FILE=\"\" TIME_UNITS=\"milliseconds\"/>\n<TIME_ORDER>\n" +
         slots + "</TIME_ORDER>\n" + tiers +
         "<LINGUISTIC_TYPE GRAPHIC_REFERENCES=\"false\" LINGUISTIC_TYPE_ID=\"default\" "
         "TIME_ALIGNABLE=\"true\"/>\n</ANNOTATION_DOCUMENT>\n";
}

// Names that a literal must escape in XQuery ('"', '&', and what looks like a
// character reference) and in XML ('<', '\''), braces (enclosed expressions
// in XQuery constructors), and non-ASCII.
constexpr const char* kBody = "Body \"main\" & <co>";
constexpr const char* kHand = "Hand {it's}";
constexpr const char* kRight = "R&amp;hand";
constexpr const char* kStep = "Step ü";

class PhaseXQueryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    REQUIRE_BASEX(server);
    session_ = Connect(*server);
    ASSERT_NE(session_, nullptr);
    const std::filesystem::path folder = dir_ / "eaf";
    std::filesystem::create_directories(folder);
    // m1: a phase that only touches another (no shared segment), a point at a
    // phase's end (shared), a point inside, overlaps, and a repeated interval.
    WriteFileOrDie(folder / "m1.eaf", ElanDocument({
                                          {kBody, kStep, 0, 1000},
                                          {kBody, kStep, 1000, 2000},
                                          {kBody, "Rest", 2000, 2600},
                                          {kHand, kRight, 1000, 1000},
                                          {kHand, kRight, 1500, 2500},
                                          {kHand, kRight, 1500, 2500},
                                          {kHand, "Lhand", 1800, 1800},
                                      }));
    // m 2: a key with a space; phases in no order; one that starts where another ends.
    WriteFileOrDie(folder / "m 2.eaf", ElanDocument({
                                           {kHand, kRight, 300, 700},
                                           {kBody, kStep, 500, 900},
                                           {kBody, kStep, 0, 400},
                                           {kHand, "Lhand", 900, 1200},
                                       }));
    WriteFileOrDie(folder / "m3.eaf", ElanDocument({{kBody, "Rest", 0, 10}}));

    std::vector<std::pair<std::string, Annotations>> motions;
    for (const char* key : {"m1", "m 2", "m3"}) {
      auto annotations = ReadAnnotationFile(folder / (std::string(key) + ".eaf"));
      ASSERT_TRUE(annotations.ok()) << annotations.status().ToString();
      motions.emplace_back(key, std::move(*annotations));
    }
    const std::string path = (dir_ / "phases.mocap").string();
    {
      auto writer = Database::Open(path, {.read_only = false, .create_if_missing = true});
      ASSERT_TRUE(writer.ok()) << writer.status().ToString();
      ASSERT_TRUE(StagePhases(writer->get(), motions).ok());
      ASSERT_TRUE((*writer)->Commit().ok());
    }
    auto reader = Database::Open(path);
    ASSERT_TRUE(reader.ok()) << reader.status().ToString();
    db_ = std::move(*reader);
    auto index = PhaseIndex::Open(*db_);
    ASSERT_TRUE(index.ok()) << index.status().ToString();
    index_ = *index;

    for (SlotTimes times : {SlotTimes::kPrecomputed, SlotTimes::kResolvedInQuery}) {
      auto created =
          session_->Command("XQUERY " + CreateDatabaseXQuery(Name(times), folder, times));
      ASSERT_TRUE(created.ok()) << created.status().ToString();
    }
  }

  static std::string Name(SlotTimes times) {
    return times == SlotTimes::kPrecomputed ? "edges" : "edges_slots";
  }

  static std::vector<std::string> SortedLines(const std::string& text) {
    std::vector<std::string> lines;
    for (size_t at = 0; at < text.size();) {
      size_t end = text.find('\n', at);
      if (end == std::string::npos) end = text.size();
      lines.push_back(text.substr(at, end - at));
      at = end + 1;
    }
    std::sort(lines.begin(), lines.end());
    return lines;
  }

  // mocapdb's hits of the conjunction of `conditions`, as HitLines, sorted.
  std::vector<std::string> MocapdbHits(const std::vector<PhaseCondition>& conditions) {
    PhaseQuery query = PhaseQuery::Phase(conditions[0].channel, conditions[0].value);
    for (size_t i = 1; i < conditions.size(); ++i) {
      query = query.And(PhaseQuery::Phase(conditions[i].channel, conditions[i].value));
    }
    auto hits = Evaluate(index_, query);
    EXPECT_TRUE(hits.ok()) << hits.status().ToString();
    std::vector<std::string> lines;
    if (hits.ok()) {
      for (const QueryHit& hit : *hits) lines.push_back(HitLine(hit));
    }
    std::sort(lines.begin(), lines.end());
    return lines;
  }

  std::vector<std::string> BaseXHits(const std::vector<PhaseCondition>& conditions, SlotTimes times,
                                     bool first_only) {
    auto result =
        session_->Command("XQUERY " + PhaseXQuery(Name(times), conditions, times, first_only));
    EXPECT_TRUE(result.ok()) << result.status().ToString();
    return result.ok() ? SortedLines(*result) : std::vector<std::string>{};
  }

  TempDir dir_;
  std::unique_ptr<BaseXSession> session_;
  std::unique_ptr<Database> db_;
  PhaseIndex index_;
};

TEST_F(PhaseXQueryTest, OneConditionEqualsMocapdbWithNamesThatNeedEscaping) {
  for (SlotTimes times : {SlotTimes::kPrecomputed, SlotTimes::kResolvedInQuery}) {
    for (const PhaseCondition& condition : std::vector<PhaseCondition>{
             {kBody, kStep}, {kHand, kRight}, {kBody, "Rest"}, {kHand, "Lhand"}}) {
      const std::vector<std::string> want = MocapdbHits({condition});
      EXPECT_FALSE(want.empty()) << condition.channel << "=" << condition.value;
      EXPECT_EQ(BaseXHits({condition}, times, false), want)
          << condition.channel << "=" << condition.value;
    }
  }
}

TEST_F(PhaseXQueryTest, TwoConditionsIntersectByTheSameRuleAsMocapdb) {
  const std::vector<PhaseCondition> step_right{{kBody, kStep}, {kHand, kRight}};
  const std::vector<std::string> want = MocapdbHits(step_right);
  // By hand: m1 [1000,1000] point at Step 0-1000's end and at 1000-2000's
  // start, [1500,2000] twice (the repeated interval); m 2 [300,400], [500,700].
  EXPECT_EQ(
      want,
      (std::vector<std::string>{
          "m 2 300 400 Body \"main\" & <co> Step ü 0 400 Hand {it's} R&amp;hand 300 700",
          "m 2 500 700 Body \"main\" & <co> Step ü 500 900 Hand {it's} R&amp;hand 300 700",
          "m1 1000 1000 Body \"main\" & <co> Step ü 0 1000 Hand {it's} R&amp;hand 1000 1000",
          "m1 1000 1000 Body \"main\" & <co> Step ü 1000 2000 Hand {it's} R&amp;hand 1000 1000",
          "m1 1500 2000 Body \"main\" & <co> Step ü 1000 2000 Hand {it's} R&amp;hand 1500 2500",
          "m1 1500 2000 Body \"main\" & <co> Step ü 1000 2000 Hand {it's} R&amp;hand 1500 2500",
      }));
  for (SlotTimes times : {SlotTimes::kPrecomputed, SlotTimes::kResolvedInQuery}) {
    EXPECT_EQ(BaseXHits(step_right, times, false), want);
    // Touching without sharing a segment is no hit: Step 500-900 and Lhand 900-1200 in m 2.
    EXPECT_EQ(BaseXHits({{kBody, kStep}, {kHand, "Lhand"}}, times, false),
              MocapdbHits({{kBody, kStep}, {kHand, "Lhand"}}));
    EXPECT_EQ(BaseXHits({{kBody, "Rest"}, {kHand, "Lhand"}}, times, false),
              MocapdbHits({{kBody, "Rest"}, {kHand, "Lhand"}}));
  }
}

TEST_F(PhaseXQueryTest, FirstOnlyIsOneOfTheHits) {
  const std::vector<PhaseCondition> step_right{{kBody, kStep}, {kHand, kRight}};
  const std::vector<std::string> all = MocapdbHits(step_right);
  for (SlotTimes times : {SlotTimes::kPrecomputed, SlotTimes::kResolvedInQuery}) {
    const std::vector<std::string> first = BaseXHits(step_right, times, true);
    ASSERT_EQ(first.size(), 1u);
    EXPECT_NE(std::find(all.begin(), all.end(), first[0]), all.end()) << first[0];
  }
  EXPECT_TRUE(BaseXHits({{kBody, "NoSuchValue"}}, SlotTimes::kPrecomputed, true).empty());
}

}  // namespace
}  // namespace mocapdb::bench
