// Every read command given a catalog of 4 shards prints what it prints for the
// whole database, byte for byte, with the same exit status: list, get, export,
// info KEY, query, select, match and features --show. The differences allowed
// (spec/catalog.md section 5): timings, blanked on both sides, and messages
// naming the catalog where the other names the database.
#include <gtest/gtest.h>

#include <regex>
#include <string>
#include <vector>

#include "tests/catalog/library_support.h"
#include "tests/test_support.h"

namespace mocapdb {
namespace {

using testing::RunMocapdb;
using testing::TempDir;

std::string WithoutTimings(const std::string& text) {
  static const std::regex json_times(R"("time_us":\{[^}]*\})");
  static const std::regex match_time(R"(evaluated in [0-9.]+ us)");
  static const std::regex select_time(R"(time: query [0-9.]+ us, dtw [0-9.]+ us, get [0-9.]+ us)");
  std::string out = std::regex_replace(text, json_times, "\"time_us\":T");
  out = std::regex_replace(out, match_time, "evaluated in T us");
  return std::regex_replace(out, select_time, "time: T");
}

std::string Replaced(std::string text, const std::string& what, const std::string& by) {
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + by.size())) {
    text.replace(at, what.size(), by);
  }
  return text;
}

// `mocapdb COMMAND SOURCE ARGS...` for the whole database and for the catalog.
void ExpectSameOutput(const std::string& whole, const std::string& catalog,
                      const std::vector<std::string>& command) {
  std::vector<std::string> on_whole = {command[0], whole};
  std::vector<std::string> on_catalog = {command[0], catalog};
  on_whole.insert(on_whole.end(), command.begin() + 1, command.end());
  on_catalog.insert(on_catalog.end(), command.begin() + 1, command.end());
  const auto expected = RunMocapdb(on_whole);
  const auto got = RunMocapdb(on_catalog);
  std::string shown;
  for (const std::string& arg : command) shown += arg + " ";
  EXPECT_EQ(got.exit_code, expected.exit_code) << shown << got.err;
  EXPECT_FALSE(expected.out.empty() && expected.err.empty()) << shown;
  EXPECT_EQ(WithoutTimings(got.out), WithoutTimings(expected.out)) << shown;
  // Messages name what they were given: the catalog where the other names the database.
  EXPECT_EQ(Replaced(got.err, catalog, "SOURCE"), Replaced(expected.err, whole, "SOURCE")) << shown;
}

void ExpectSameExport(const std::string& whole, const std::string& catalog, const std::string& key,
                      const TempDir& dir) {
  for (const char* extension : {".bvh", ".npz"}) {
    const std::string from_whole = (dir / ("whole-" + key + extension)).string();
    const std::string from_catalog = (dir / ("catalog-" + key + extension)).string();
    ASSERT_EQ(RunMocapdb({"export", whole, key, from_whole, "--frames", "5:60"}).exit_code, 0);
    auto exported = RunMocapdb({"export", catalog, key, from_catalog, "--frames", "5:60"});
    ASSERT_EQ(exported.exit_code, 0) << exported.err;
    EXPECT_EQ(testing::ReadFileOrDie(from_catalog), testing::ReadFileOrDie(from_whole))
        << key << extension;
  }
}

TEST(CatalogCommands, FourShardsPrintWhatTheWholeGeneratedDatabasePrints) {
  TempDir dir;
  const std::string whole = testing::BuildGeneratedLibrary(dir.path());
  ASSERT_FALSE(whole.empty());
  const std::string catalog = testing::ShardInto4(whole, "hash", dir / "shards");
  ASSERT_FALSE(catalog.empty());
  for (const std::vector<std::string>& command : std::vector<std::vector<std::string>>{
           {"list"},
           {"list", "--json"},
           {"get", "synth_0003", "--frames", "0:4"},
           {"get", "synth_0003", "--at", "0.5", "--json", "--positions"},
           {"get", "synth_0030"},
           {"info", "synth_0005", "--json"},
           {"query", "ForwardD"},
           {"query", "Dribble=ForwardD & Hand=Rhand", "--json"},
           {"query", "ForwardD | StillD", "--lazy", "--limit", "9"},
           {"query", "ForwardX"},
           {"phases"},
           {"phases", "synth_0004", "--json"},
           {"select", "--after", "synth_0001", "--query", "ForwardD", "--pick", "k=3", "--json"},
           {"select", "--after", "synth_0002@200", "--query", "ForwardD", "--threshold", "40"},
           {"select", "--after", "synth_0004", "--query", "StillD | BackwardD"},
           {"match", "--after", "synth_0001@120", "--k", "8", "--json"},
           {"match", "--after", "synth_0006@50", "--k", "5", "--query", "Dribble=ForwardD",
            "--rerank", "dtw", "--explain"},
           {"features", "--show", "synth_0002", "--frames", "10:13", "--json"},
       }) {
    ExpectSameOutput(whole, catalog, command);
  }
  ExpectSameExport(whole, catalog, "synth_0009", dir);
}

TEST(CatalogCommands, FourShardsPrintWhatTheWholeCmuDatabasePrints) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  TempDir dir;
  const std::string whole = testing::BuildCmuLibrary(dir.path(), data);
  ASSERT_FALSE(whole.empty());
  const std::string catalog = testing::ShardInto4(whole, "key-prefix", dir / "shards");
  ASSERT_FALSE(catalog.empty());
  for (const std::vector<std::string>& command : std::vector<std::vector<std::string>>{
           {"list", "--json"},
           {"get", "131_02", "--frames", "100:103", "--json"},
           {"query", "Dribble=ForwardD & Hand=Rhand", "--json"},
           {"query", "Rhand then[<=1000ms] Lhand"},
           {"select", "--after", "131_01", "--query", "ForwardD", "--pick", "k=4", "--json"},
           {"select", "--after", "006_01", "--query", "ForwardD", "--pick", "best"},
           {"match", "--after", "006_02@100", "--k", "10", "--json"},
           {"match", "--after", "131_02@300", "--k", "6", "--query", "BackwardD", "--json"},
           {"features", "--show", "05_06", "--frames", "0:3"},
       }) {
    ExpectSameOutput(whole, catalog, command);
  }
  ExpectSameExport(whole, catalog, "05_06", dir);
}

TEST(CatalogCommands, InfoSummarisesTheCatalogsEntries) {
  TempDir dir;
  const std::string whole = testing::BuildGeneratedLibrary(dir.path());
  ASSERT_FALSE(whole.empty());
  const std::string catalog = testing::ShardInto4(whole, "hash", dir / "shards");
  auto info = RunMocapdb({"info", catalog});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("databases: 4\nmotions: 12 (4800 frames)\n"), std::string::npos)
      << info.out;
  EXPECT_NE(info.out.find("  line 2: shard-000.mocapdb: "), std::string::npos) << info.out;
  auto json = RunMocapdb({"info", catalog, "--json"});
  ASSERT_EQ(json.exit_code, 0) << json.err;
  EXPECT_NE(json.out.find("\"motions\":12,\"frames\":4800,\"damaged\":0"), std::string::npos)
      << json.out;
}

}  // namespace
}  // namespace mocapdb
