// End-to-end: mocapdb annotate, query and phases, run as a user would.
#include <gtest/gtest.h>

#include <sstream>

#include "tests/test_support.h"

namespace mocapdb {
namespace {

using testing::FilesUnder;
using testing::RunMocapdb;
using testing::TempDir;
using testing::WriteFileOrDie;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Annotates a fresh database with every cmu06 file of `extension`.
std::string Annotated(const TempDir& dir, const std::filesystem::path& data,
                      const std::string& extension) {
  const std::string db = (dir / "cmu06.mocap").string();
  std::vector<std::string> args = {"annotate", db};
  for (const auto& file : FilesUnder(data / "annotations/cmu06" / extension.substr(1), extension)) {
    args.push_back(file.string());
  }
  const auto result = RunMocapdb(args);
  EXPECT_EQ(result.exit_code, 0) << result.err;
  return db;
}

TEST(QueryCommands, HelpDescribesEachCommand) {
  for (const char* command : {"annotate", "query", "phases"}) {
    const auto result = RunMocapdb({command, "--help"});
    EXPECT_EQ(result.exit_code, 0) << command;
    EXPECT_NE(result.out.find(std::string("usage: mocapdb ") + command), std::string::npos);
  }
  EXPECT_EQ(RunMocapdb({"query"}).exit_code, 2);
  EXPECT_EQ(RunMocapdb({"annotate", "only-a-db"}).exit_code, 2);
  EXPECT_EQ(RunMocapdb({"query", "db", "x", "--limit", "many"}).exit_code, 2);
}

TEST(QueryCommands, AnnotateThenQueryGivesTable1Counts) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  for (const char* extension : {".eaf", ".anvil"}) {
    TempDir dir;
    const std::string db = Annotated(dir, data, extension);
    for (const char* flag : {"--json", "--lazy"}) {
      const auto rhand = RunMocapdb({"query", db, "Dribble=ForwardD & Hand=Rhand", flag});
      ASSERT_EQ(rhand.exit_code, 0) << rhand.err;
      const auto lines = Lines(rhand.out);
      const size_t hits = std::string(flag) == "--json" ? lines.size() : lines.size() - 1;
      EXPECT_EQ(hits, 52u) << extension << " " << flag;
    }
    const auto lhand = RunMocapdb({"query", db, "Dribble=BackwardD & Hand=Lhand"});
    ASSERT_EQ(lhand.exit_code, 0) << lhand.err;
    EXPECT_EQ(Lines(lhand.out).back(), "3 hits") << extension;
  }
}

TEST(QueryCommands, JsonLinesCarryKeyTimesNullFramesAndPhases) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  TempDir dir;
  const std::string db = Annotated(dir, data, ".eaf");
  const auto result =
      RunMocapdb({"query", db, "Dribble=ForwardD & Hand=Rhand", "--json", "--limit", "1"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.out,
            "{\"key\":\"006_02\",\"start_ms\":187,\"end_ms\":794,\"start_frame\":null,"
            "\"end_frame\":null,\"damaged\":false,\"phases\":[{\"channel\":\"Dribble\","
            "\"value\":\"ForwardD\","
            "\"start_ms\":150,\"end_ms\":828},{\"channel\":\"Hand\",\"value\":\"Rhand\","
            "\"start_ms\":187,\"end_ms\":794}]}\n");
}

TEST(QueryCommands, PhasesListsChannelsAndValueCounts) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  TempDir dir;
  const std::string db = Annotated(dir, data, ".eaf");
  const auto all = RunMocapdb({"phases", db, "--json"});
  ASSERT_EQ(all.exit_code, 0) << all.err;
  EXPECT_NE(all.out.find("{\"name\":\"Dribble\",\"query_name\":\"Dribble\",\"values\":{"
                         "\"BackwardD\":24,\"ForwardD\":79,\"StillD\":26},\"query_values\":["
                         "\"BackwardD\",\"ForwardD\",\"StillD\"]}"),
            std::string::npos)
      << all.out;
  const auto one = RunMocapdb({"phases", db, "006_02", "--json"});
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(
      one.out,
      "{\"channels\":[{\"name\":\"Dribble\",\"query_name\":\"Dribble\",\"values\":{"
      "\"ForwardD\":10},\"query_values\":[\"ForwardD\"]},{\"name\":\"Hand\",\"query_name\":"
      "\"Hand\",\"values\":{\"Lhand\":3,\"Rhand\":7},\"query_values\":[\"Lhand\",\"Rhand\"]}]}\n");
  const auto missing = RunMocapdb({"phases", db, "006_99"});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("no phases for motion key '006_99'"), std::string::npos);
}

TEST(QueryCommands, WrongQueryPointsAtTheColumnAndSuggests) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  TempDir dir;
  const std::string db = Annotated(dir, data, ".eaf");
  const auto result = RunMocapdb({"query", db, "Dribble=ForwardD & Hnad=Rhand"});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.err,
            "mocapdb query: query:1:20: unknown channel 'Hnad'; did you mean 'Hand'?\n"
            "  Dribble=ForwardD & Hnad=Rhand\n"
            "                     ^\n");
}

TEST(QueryCommands, KeyOptionAndReannotationReplacePhases) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  TempDir dir;
  const std::string db = (dir / "new.mocap").string();
  const auto eaf = data / "annotations/cmu06/eaf";
  auto first = RunMocapdb({"annotate", db, (eaf / "006_02.eaf").string(), "--key", "clip"});
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_EQ(Lines(RunMocapdb({"query", db, "ForwardD & key=clip"}).out).back(), "10 hits");
  auto second = RunMocapdb({"annotate", db, (eaf / "006_03.eaf").string(), "--key", "clip"});
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_EQ(Lines(RunMocapdb({"query", db, "ForwardD & key=clip"}).out).back(), "8 hits");
}

TEST(QueryCommands, ABadFileStoresNothingAndFails) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  TempDir dir;
  const std::string db = (dir / "db.mocap").string();
  WriteFileOrDie(dir / "broken.eaf", "<ANNOTATION_DOCUMENT><TIER TIER_ID=\"x\">");
  const auto result =
      RunMocapdb({"annotate", db, (data / "annotations/cmu06/eaf/006_02.eaf").string(),
                  (dir / "broken.eaf").string()});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find("broken.eaf:1:"), std::string::npos) << result.err;
  EXPECT_FALSE(std::filesystem::exists(db));
  WriteFileOrDie(dir / "notes.txt", "not annotations");
  const auto other = RunMocapdb({"annotate", db, (dir / "notes.txt").string()});
  EXPECT_EQ(other.exit_code, 1);
  EXPECT_NE(other.err.find("expected .eaf or .anvil"), std::string::npos);
}

}  // namespace
}  // namespace mocapdb
