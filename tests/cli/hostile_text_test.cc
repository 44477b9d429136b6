// Names from input files (file stems that become motion keys, BVH joint
// names, annotation values) may hold control characters and bytes that are
// not UTF-8. `--json` output must stay valid JSON (checked by a strict
// parser) and text output must not carry a terminal control sequence. Also
// the commands' argument limits: annotate --key, query --max-memory.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "tests/cli/strict_json.h"
#include "tests/test_support.h"

namespace mocapdb {
namespace {

using testing::CommandResult;
using testing::IsStrictJson;
using testing::RunMocapdb;
using testing::TempDir;
using testing::WriteFileOrDie;

// ESC [2J (clear screen), an OSC title with BEL, DEL, the C1 control CSI
// (U+009B), a lone continuation byte and 0xFF: every kind of byte that must
// not reach a terminal raw or a JSON document as is.
const std::string kHostile =
    "a\x1b[2J\x1b]0;owned\x07"
    "b\x7f\xc2\x9b"
    "c\x80\xff";

// Bytes that must not appear in text output.
bool HasTerminalControl(const std::string& text) {
  for (size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == 0x1b || c == 0x07 || c == 0x7f || c == 0xff || c == 0x80) return true;
    if (c == 0xc2 && i + 1 < text.size() && static_cast<unsigned char>(text[i + 1]) == 0x9b) {
      return true;
    }
  }
  return false;
}

void ExpectJsonLines(const std::string& out, const std::string& what) {
  ASSERT_FALSE(out.empty()) << what;
  size_t begin = 0;
  while (begin < out.size()) {
    const size_t end = out.find('\n', begin);
    const std::string line = out.substr(begin, end - begin);
    std::string error;
    EXPECT_TRUE(IsStrictJson(line, &error)) << what << ": " << error;
    if (end == std::string::npos) break;
    begin = end + 1;
  }
}

std::string Bvh(const std::string& root_name) {
  return "HIERARCHY\nROOT " + root_name +
         "\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Zrotation Yrotation Xrotation\n"
         "  End Site\n  {\n    OFFSET 0 1 0\n  }\n}\nMOTION\nFrames: 2\n"
         "Frame Time: 0.01\n0 0 0\n10 20 30\n";
}

std::string Eaf(const std::string& value) {
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<ANNOTATION_DOCUMENT FORMAT="3.0" VERSION="3.0">
  <HEADER MEDIA_FILE="" TIME_UNITS="milliseconds"/>
  <TIME_ORDER><TIME_SLOT TIME_SLOT_ID="t1" TIME_VALUE="0"/>
    <TIME_SLOT TIME_SLOT_ID="t2" TIME_VALUE="15"/></TIME_ORDER>
  <TIER LINGUISTIC_TYPE_REF="top" TIER_ID="T"><ANNOTATION>
    <ALIGNABLE_ANNOTATION ANNOTATION_ID="a1" TIME_SLOT_REF1="t1" TIME_SLOT_REF2="t2">
      <ANNOTATION_VALUE>)" +
         value + R"(</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION></TIER>
  <LINGUISTIC_TYPE LINGUISTIC_TYPE_ID="top" TIME_ALIGNABLE="true"/>
</ANNOTATION_DOCUMENT>)";
}

TEST(HostileText, JsonStaysValidAndTextCarriesNoControlSequence) {
  TempDir dir;
  const std::string bvh = (dir / (kHostile + ".bvh")).string();
  WriteFileOrDie(bvh, Bvh(kHostile));
  // The motion key is the file stem; the annotation value is plain text
  // (XML cannot carry these bytes), the key carries them into the index.
  const std::string eaf = (dir / (kHostile + ".eaf")).string();
  WriteFileOrDie(eaf, Eaf("v"));
  const std::string db = (dir / "db.mocap").string();
  ASSERT_EQ(RunMocapdb({"import", db, bvh}).exit_code, 0);
  ASSERT_EQ(RunMocapdb({"annotate", db, eaf}).exit_code, 0);

  for (const std::vector<std::string>& json_command :
       {std::vector<std::string>{"inspect", bvh, "--json"},
        std::vector<std::string>{"get", db, kHostile, "--json"},
        std::vector<std::string>{"query", db, "v", "--json"},
        std::vector<std::string>{"phases", db, "--json"}}) {
    const CommandResult result = RunMocapdb(json_command);
    ASSERT_EQ(result.exit_code, 0) << json_command[0] << ": " << result.err;
    ExpectJsonLines(result.out, json_command[0]);
  }
  for (const std::vector<std::string>& text_command :
       {std::vector<std::string>{"inspect", bvh}, std::vector<std::string>{"list", db},
        std::vector<std::string>{"info", db, kHostile},
        std::vector<std::string>{"get", db, kHostile, "--frames", "0:1"},
        std::vector<std::string>{"query", db, "v"}}) {
    const CommandResult result = RunMocapdb(text_command);
    ASSERT_EQ(result.exit_code, 0) << text_command[0] << ": " << result.err;
    EXPECT_FALSE(HasTerminalControl(result.out)) << text_command[0] << ": " << result.out;
    EXPECT_NE(result.out.find("a\\x1B[2J"), std::string::npos) << result.out;
  }
  // Errors quote names too.
  const CommandResult missing = RunMocapdb({"get", db, kHostile + "x"});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_FALSE(HasTerminalControl(missing.err)) << missing.err;
}

TEST(HostileText, AnnotateKeyIsBoundedByTheDatabaseKeyLimit) {
  TempDir dir;
  const std::string eaf = (dir / "clip.eaf").string();
  WriteFileOrDie(eaf, Eaf("v"));
  const std::string db = (dir / "db.mocap").string();
  const CommandResult long_key = RunMocapdb({"annotate", db, eaf, "--key", std::string(5000, 'k')});
  EXPECT_EQ(long_key.exit_code, 2) << long_key.err;
  EXPECT_NE(long_key.err.find("--key must have 1 to 4096 bytes"), std::string::npos)
      << long_key.err;
  EXPECT_FALSE(std::filesystem::exists(db));
  const CommandResult longest = RunMocapdb({"annotate", db, eaf, "--key", std::string(4096, 'k')});
  EXPECT_EQ(longest.exit_code, 0) << longest.err;
}

TEST(HostileText, QueryOverItsMemoryBudgetFailsClearly) {
  TempDir dir;
  // 60 overlapping phases: `v & v & v & v` has 60^4 = 13 million hits.
  std::string slots;
  std::string annotations;
  for (int i = 0; i < 60; ++i) {
    const std::string n = std::to_string(i);
    slots += "<TIME_SLOT TIME_SLOT_ID=\"s" + n + "\" TIME_VALUE=\"" + n + "\"/>";
    slots +=
        "<TIME_SLOT TIME_SLOT_ID=\"e" + n + "\" TIME_VALUE=\"" + std::to_string(10000 + i) + "\"/>";
    annotations += "<ANNOTATION><ALIGNABLE_ANNOTATION ANNOTATION_ID=\"a" + n +
                   "\" TIME_SLOT_REF1=\"s" + n + "\" TIME_SLOT_REF2=\"e" + n +
                   "\"><ANNOTATION_VALUE>v</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION>";
  }
  std::string eaf = R"(<?xml version="1.0" encoding="UTF-8"?>
<ANNOTATION_DOCUMENT FORMAT="3.0" VERSION="3.0"><HEADER MEDIA_FILE="" TIME_UNITS="milliseconds"/>
<TIME_ORDER>)" + slots +
                    "</TIME_ORDER><TIER LINGUISTIC_TYPE_REF=\"top\" TIER_ID=\"T\">" + annotations +
                    R"(</TIER><LINGUISTIC_TYPE LINGUISTIC_TYPE_ID="top" TIME_ALIGNABLE="true"/>
</ANNOTATION_DOCUMENT>)";
  WriteFileOrDie(dir / "dense.eaf", eaf);
  const std::string db = (dir / "db.mocap").string();
  ASSERT_EQ(RunMocapdb({"annotate", db, (dir / "dense.eaf").string()}).exit_code, 0);
  for (const char* mode : {"--lazy", "--json"}) {
    const CommandResult result =
        RunMocapdb({"query", db, "v & v & v & v", mode, "--max-memory", "8"});
    EXPECT_EQ(result.exit_code, 1) << mode << ": " << result.err;
    EXPECT_NE(result.err.find("motion 'dense': query exceeds its memory budget of 8 MiB"),
              std::string::npos)
        << result.err;
    // A limit computes no hit after the last it prints: 5 fit in the budget.
    const CommandResult first =
        RunMocapdb({"query", db, "v & v & v & v", mode, "--limit", "5", "--max-memory", "8"});
    EXPECT_EQ(first.exit_code, 0) << mode << ": " << first.err;
    EXPECT_EQ(std::count(first.out.begin(), first.out.end(), '\n'),
              std::string(mode) == "--json" ? 5 : 6)
        << first.out;
  }
  const CommandResult fits = RunMocapdb({"query", db, "v & v", "--max-memory", "8"});
  EXPECT_EQ(fits.exit_code, 0) << fits.err;
  EXPECT_NE(fits.out.find("3600 hits"), std::string::npos);
  EXPECT_EQ(RunMocapdb({"query", db, "v", "--max-memory", "lots"}).exit_code, 2);
  EXPECT_EQ(RunMocapdb({"query", db, "v", "--timeout", "-1"}).exit_code, 2);
}

}  // namespace
}  // namespace mocapdb
