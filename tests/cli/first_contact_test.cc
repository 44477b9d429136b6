// What a new user meets first (issue 31): usage errors that keep the cause on
// screen and suggest the nearest name, annotations on keys without a motion
// named and counted, messages that say which option fixes them, counts in the
// right number, phase values printed as a query takes them back.
#include <gtest/gtest.h>

#include <regex>
#include <string>
#include <vector>

#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Two generated motions (BVH + ELAN) under dir/corpus, imported into dir/db.mocap.
struct Imported {
  explicit Imported(const TempDir& dir) : corpus(dir / "corpus"), db((dir / "db.mocap").string()) {
    EXPECT_EQ(RunMocapdb(
                  {"generate", corpus.string(), "--motions", "2", "--frames", "120", "--seed", "5"})
                  .exit_code,
              0);
    for (const auto& path : FilesUnder(corpus, ".bvh")) keys.push_back(path.stem().string());
    import = RunMocapdb({"import", db, corpus.string()});
    EXPECT_EQ(import.exit_code, 0) << import.err;
  }
  std::filesystem::path corpus;
  std::string db;
  std::vector<std::string> keys;
  CommandResult import;
};

TEST(FirstContact, AUsageErrorIsItsCauseAndWhereTheHelpIs) {
  TempDir dir;
  const CommandResult option = RunMocapdb({"query", "db.mocap", "x", "--limt", "5"});
  EXPECT_EQ(option.exit_code, 2);
  EXPECT_EQ(option.err,
            "mocapdb query: unknown option --limt (did you mean '--limit'?)\n"
            "see 'mocapdb query --help'\n");
  const CommandResult missing = RunMocapdb({"select", "db.mocap", "--query", "x"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(missing.err,
            "mocapdb select: --after and --query are required\nsee 'mocapdb select --help'\n");
  const CommandResult far = RunMocapdb({"query", "db.mocap", "x", "--zzzzzz"});
  EXPECT_EQ(far.err, "mocapdb query: unknown option --zzzzzz\nsee 'mocapdb query --help'\n");
  const CommandResult subcommand = RunMocapdb({"imprt", "db.mocap"});
  EXPECT_EQ(subcommand.exit_code, 2);
  EXPECT_EQ(subcommand.err,
            "mocapdb: unknown subcommand 'imprt' (did you mean 'import'?)\nsee 'mocapdb --help'\n");
}

TEST(FirstContact, VersionIsTheProjectVersion) {
  const CommandResult version = RunMocapdb({"--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_TRUE(std::regex_match(version.out, std::regex("mocapdb [0-9]+\\.[0-9]+\\.[0-9]+\n")))
      << version.out;
}

TEST(FirstContact, AMistypedKeySuggestsTheNearestStoredOne) {
  TempDir dir;
  Imported imported(dir);
  const std::string key = imported.keys.front();
  const std::string typo = key.substr(0, key.size() - 1);
  for (const char* command : {"get", "info"}) {
    const CommandResult result = RunMocapdb({command, imported.db, typo});
    EXPECT_EQ(result.exit_code, 1);
    EXPECT_TRUE(Contains(result.err, "no motion '" + typo + "' (did you mean '")) << result.err;
  }
}

TEST(FirstContact, AnnotateOnAKeyWithoutMotionWarnsCountsAndQueryAndSelectSaySo) {
  TempDir dir;
  Imported imported(dir);
  const std::string eaf = (imported.corpus / (imported.keys.front() + ".eaf")).string();
  const CommandResult real = RunMocapdb({"annotate", imported.db, eaf});
  ASSERT_EQ(real.exit_code, 0) << real.err;
  EXPECT_EQ(real.err, "");
  const CommandResult phantom = RunMocapdb({"annotate", imported.db, eaf, "--key", "ghost"});
  ASSERT_EQ(phantom.exit_code, 0) << phantom.err;
  EXPECT_TRUE(Contains(phantom.err, "warning: no motion 'ghost' in " + imported.db)) << phantom.err;
  EXPECT_TRUE(Contains(phantom.out, "annotated 1 motion (")) << phantom.out;
  EXPECT_TRUE(Contains(phantom.out, "from 1 file; 1 key has no motion\n")) << phantom.out;

  const CommandResult query = RunMocapdb({"query", imported.db, "Dribble=ForwardD"});
  ASSERT_EQ(query.exit_code, 0) << query.err;
  std::smatch count;
  ASSERT_TRUE(std::regex_search(
      query.err, count,
      std::regex("^mocapdb query: note: ([0-9]+) hits? ha(s|ve) no raw data \\(`frames -`: "
                 "annotated keys with no motion imported\\)\n$")))
      << query.err;
  const std::string phantom_hits = count[1];

  const CommandResult select = RunMocapdb(
      {"select", imported.db, "--after", imported.keys.front(), "--query", "Dribble=ForwardD"});
  ASSERT_EQ(select.exit_code, 0) << select.err;
  EXPECT_TRUE(Contains(
      select.out, "skipped: " + phantom_hits + " without raw data (annotated, never imported))"))
      << select.out;
  const CommandResult json = RunMocapdb({"select", imported.db, "--after", imported.keys.front(),
                                         "--query", "Dribble=ForwardD", "--json"});
  EXPECT_TRUE(Contains(json.out, "\"skipped_because\":{\"no_motion\":" + phantom_hits +
                                     ",\"other_skeleton\":0,\"no_frames\":0}"))
      << json.out;
}

TEST(FirstContact, SelectSaysWhichRuleChoseAndDefaultsToBestWithoutAThreshold) {
  TempDir dir;
  Imported imported(dir);
  ASSERT_EQ(RunMocapdb({"annotate", imported.db, imported.corpus.string()}).exit_code, 0);
  const std::vector<std::string> select = {
      "select", imported.db, "--after", imported.keys.front(), "--query", "Dribble=ForwardD"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = select;
    args.insert(args.end(), extra.begin(), extra.end());
    return RunMocapdb(args);
  };
  const CommandResult plain = with({});
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_TRUE(Contains(plain.out, "pick best (the default without --threshold")) << plain.out;
  EXPECT_EQ(with({"--json"}).out.find("\"mode\":\"best\""),
            with({"--json", "--pick", "best"}).out.find("\"mode\":\"best\""));
  const CommandResult threshold = with({"--threshold", "1000"});
  EXPECT_TRUE(Contains(threshold.out, "pick first (the default with --threshold")) << threshold.out;
  EXPECT_TRUE(Contains(with({"--pick", "first"}).out, "pick first (--pick)"));
}

TEST(FirstContact, MessagesNameTheirCauseAndTheOptionThatFixesIt) {
  TempDir dir;
  Imported imported(dir);
  EXPECT_TRUE(Contains(imported.import.out, "created new database " + imported.db))
      << imported.import.out;
  const std::string bvh = (imported.corpus / (imported.keys.front() + ".bvh")).string();
  const CommandResult again = RunMocapdb({"import", imported.db, bvh});
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_TRUE(Contains(again.err, "`mocapdb import --replace` replaces it")) << again.err;
  EXPECT_FALSE(Contains(again.out, "created new database")) << again.out;
  EXPECT_TRUE(Contains(again.out, "imported 0 motions (0 frames) from 1 file as")) << again.out;

  const CommandResult missing = RunMocapdb({"annotate", imported.db, "missing.eaf"});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_TRUE(Contains(missing.err, "missing.eaf: no such file or directory")) << missing.err;
  EXPECT_FALSE(Contains(missing.err, "not an annotation file")) << missing.err;

  const std::string fresh = (dir / "fresh.mocap").string();
  const std::string eaf = (imported.corpus / (imported.keys.front() + ".eaf")).string();
  const CommandResult created = RunMocapdb({"annotate", fresh, eaf});
  EXPECT_TRUE(Contains(created.out, "created new database " + fresh)) << created.out;
  EXPECT_FALSE(Contains(RunMocapdb({"annotate", fresh, eaf}).out, "created new database"));
  EXPECT_TRUE(Contains(RunMocapdb({"check", imported.db}).out, " fragments, 1 skeleton verified"));
  EXPECT_EQ(RunMocapdb({"rm", imported.db, imported.keys.front()}).out, "deleted 1 motion\n");
}

// A value holding quotes, as the ELAN files of the shared data have them.
std::string EafWithValue(const std::string& escaped_value) {
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<ANNOTATION_DOCUMENT FORMAT="3.0" VERSION="3.0">
  <HEADER MEDIA_FILE="" TIME_UNITS="milliseconds"/>
  <TIME_ORDER><TIME_SLOT TIME_SLOT_ID="t1" TIME_VALUE="0"/>
    <TIME_SLOT TIME_SLOT_ID="t2" TIME_VALUE="15"/></TIME_ORDER>
  <TIER LINGUISTIC_TYPE_REF="top" TIER_ID="Gloss"><ANNOTATION>
    <ALIGNABLE_ANNOTATION ANNOTATION_ID="a1" TIME_SLOT_REF1="t1" TIME_SLOT_REF2="t2">
      <ANNOTATION_VALUE>)" +
         escaped_value + R"(</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION></TIER>
  <LINGUISTIC_TYPE LINGUISTIC_TYPE_ID="top" TIME_ALIGNABLE="true"/>
</ANNOTATION_DOCUMENT>)";
}

TEST(FirstContact, PhaseValuesArePrintedAsAQueryTakesThemBack) {
  TempDir dir;
  const std::string eaf = (dir / "clip.eaf").string();
  WriteFileOrDie(eaf, EafWithValue("It means &quot;This apple\\pear&quot;."));
  const std::string db = (dir / "db.mocap").string();
  ASSERT_EQ(RunMocapdb({"annotate", db, eaf}).exit_code, 0);
  const std::string written = R"("It means \"This apple\\pear\".")";
  const CommandResult phases = RunMocapdb({"phases", db});
  EXPECT_EQ(phases.out, "Gloss:  " + written + " 1\n");
  const CommandResult query = RunMocapdb({"query", db, "Gloss=" + written});
  ASSERT_EQ(query.exit_code, 0) << query.err;
  EXPECT_TRUE(Contains(query.out, "  Gloss=" + written + "\n1 hit\n")) << query.out;
  EXPECT_TRUE(Contains(query.err, "note: 1 hit has no raw data")) << query.err;
}

}  // namespace
}  // namespace mocapdb::testing
