#include "annotation/anvil_reader.h"

#include <gtest/gtest.h>

#include <map>

#include "tests/test_support.h"

namespace mocapdb {
namespace {

using testing::TempDir;
using testing::WriteFileOrDie;

std::map<std::string, size_t> CountByChannel(const AnvilDocument& doc) {
  std::map<std::string, size_t> counts;
  for (const AnnotatedPhase& p : doc.annotations.phases) ++counts[p.channel];
  return counts;
}

const char kSpec[] = R"(<?xml version="1.0" encoding="ISO-8859-1"?>
<annotation-spec><body>
  <track-spec name="words" type="primary"><attribute name="token"/></track-spec>
  <group name="gesture">
    <track-spec name="phase" type="primary">
      <attribute name="type"/><attribute name="hand"/>
    </track-spec>
    <track-spec name="unit" type="span" ref="gesture.phase"><attribute name="kind"/></track-spec>
  </group>
  <track-spec name="beat" type="primarypoint"><attribute name="strength"/></track-spec>
  <track-spec name="mood" type="singleton" ref="words"><attribute name="m"/></track-spec>
  <track-spec name="syllables" type="subdivision" ref="words"><attribute name="s"/></track-spec>
</body></annotation-spec>)";

const char kBody[] = R"(
<annotation>
  <head><specification src="C:\Users\someone\Desktop\spec.xml"/></head>
  <body>
    <track name="words" type="primary">
      <el index="0" start="0.5" end="1.25"><attribute name="token">caf%s</attribute></el>
      <el index="1" start="1.25" end="2"><attribute name="token">  two  </attribute></el>
    </track>
    <track name="gesture.phase" type="primary">
      <el index="0" start="0.1" end="0.2"><attribute name="type">prep</attribute>
        <attribute name="hand">left</attribute></el>
      <el index="1" start="0.2" end="0.9"><attribute name="type">stroke</attribute></el>
      <el index="2" start="0.9" end="1.0"></el>
    </track>
    <track name="gesture.unit" type="span">
      <el index="0" start="0" end="1"><attribute name="kind">beat</attribute></el>
    </track>
    <track name="beat" type="primarypoint">
      <el index="0" time="1.5"><attribute name="strength">high</attribute></el>
    </track>
    <track name="mood" type="singleton">
      <el index="0" ref="1"><attribute name="m">calm</attribute></el>
    </track>
    <track name="syllables" type="subdivision">
      <el-group ref="0">
        <el index="0"><attribute name="s">ca</attribute></el>
        <el index="1"><attribute name="s">fe</attribute></el>
      </el-group>
      <el-group ref="1">
        <el index="2" start="1.3" end="1.4"><attribute name="s">t</attribute></el>
      </el-group>
    </track>
  </body>
</annotation>)";

std::string Body(const std::string& e_acute) {
  std::string body = kBody;
  body.replace(body.find("%s"), 2, e_acute);
  return body;
}

const AnnotatedPhase* Find(const AnvilDocument& doc, const std::string& channel,
                           const std::string& value) {
  for (const AnnotatedPhase& p : doc.annotations.phases) {
    if (p.channel == channel && p.value == value) return &p;
  }
  return nullptr;
}

// Writes the spec and an .anvil file in `encoding` into `dir`; returns the path.
std::string WriteAnvil(const TempDir& dir, const std::string& bytes) {
  WriteFileOrDie(dir / "spec.xml", kSpec);
  WriteFileOrDie(dir / "test.anvil", bytes);
  return (dir / "test.anvil").string();
}

void ExpectEveryTrackType(const AnvilDocument& doc) {
  EXPECT_EQ(doc.tracks.size(), 6u);
  const AnnotatedPhase* cafe = Find(doc, "words", "café");
  ASSERT_NE(cafe, nullptr);
  EXPECT_EQ(cafe->start_us, 500'000);
  EXPECT_EQ(cafe->end_us, 1'250'000);
  EXPECT_NE(Find(doc, "words", "two"), nullptr);  // trimmed
  ASSERT_NE(Find(doc, "gesture.phase[type]", "prep"), nullptr);
  EXPECT_EQ(Find(doc, "gesture.phase[hand]", "left")->end_us, 200'000);
  EXPECT_NE(Find(doc, "gesture.phase", ""), nullptr);  // an element without attributes
  const AnnotatedPhase* unit = Find(doc, "gesture.unit", "beat");
  ASSERT_NE(unit, nullptr);
  EXPECT_EQ(unit->start_us, 100'000);
  EXPECT_EQ(unit->end_us, 900'000);
  const AnnotatedPhase* beat = Find(doc, "beat", "high");
  ASSERT_NE(beat, nullptr);
  EXPECT_EQ(beat->start_us, 1'500'000);
  EXPECT_EQ(beat->end_us, 1'500'000);
  const AnnotatedPhase* mood = Find(doc, "mood", "calm");
  ASSERT_NE(mood, nullptr);
  EXPECT_EQ(mood->start_us, 1'250'000);
  EXPECT_EQ(mood->end_us, 2'000'000);
  const AnnotatedPhase* fe = Find(doc, "syllables", "fe");
  ASSERT_NE(fe, nullptr);
  EXPECT_EQ(fe->start_us, 875'000);
  EXPECT_EQ(fe->end_us, 1'250'000);
  EXPECT_EQ(Find(doc, "syllables", "t")->start_us, 1'300'000);
}

TEST(AnvilReader, ReadsEveryTrackTypeWithAWindowsSpecPath) {
  TempDir dir;
  auto doc = ReadAnvilFile(
      WriteAnvil(dir, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>" + Body("\xC3\xA9")));
  ASSERT_TRUE(doc.ok()) << doc.status().ToString();
  EXPECT_EQ(doc->spec_path.filename(), "spec.xml");
  ExpectEveryTrackType(*doc);
}

TEST(AnvilReader, ReadsUtf16WithABom) {
  TempDir dir;
  const std::string utf8 = "<?xml version=\"1.0\" encoding=\"UTF-16\"?>" + Body("\xC3\xA9");
  std::string utf16 = "\xFF\xFE";  // little-endian BOM; the text is ASCII but for é
  for (size_t i = 0; i < utf8.size(); ++i) {
    if (utf8.compare(i, 2, "\xC3\xA9") == 0) {
      utf16 += "\xE9";
      utf16 += '\0';
      ++i;
      continue;
    }
    utf16 += utf8[i];
    utf16 += '\0';
  }
  auto doc = ReadAnvilFile(WriteAnvil(dir, utf16));
  ASSERT_TRUE(doc.ok()) << doc.status().ToString();
  ExpectEveryTrackType(*doc);
}

TEST(AnvilReader, ReadsIso88591) {
  TempDir dir;
  auto doc = ReadAnvilFile(
      WriteAnvil(dir, "<?xml version=\"1.0\" encoding=\"ISO-8859-1\"?>" + Body("\xE9")));
  ASSERT_TRUE(doc.ok()) << doc.status().ToString();
  ExpectEveryTrackType(*doc);
}

TEST(AnvilReader, ReadsUtf8ThatClaimsToBeUtf16) {
  TempDir dir;
  auto doc = ReadAnvilFile(
      WriteAnvil(dir, "<?xml version=\"1.0\" encoding=\"UTF-16\"?>" + Body("\xC3\xA9")));
  ASSERT_TRUE(doc.ok()) << doc.status().ToString();
  ExpectEveryTrackType(*doc);
}

TEST(AnvilReader, KeraalFileWithItsAbsoluteWindowsSpecPath) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  auto doc = ReadAnvilFile((data / "anvil/G1A-CTK-R1-Brest-022.anvil").string());
  ASSERT_TRUE(doc.ok()) << doc.status().ToString();
  EXPECT_EQ(doc->spec_path.filename(), "keraalSpec.xml");
  ASSERT_EQ(doc->tracks.size(), 2u);
  EXPECT_EQ(CountByChannel(*doc), (std::map<std::string, size_t>{
                                      {"Global error[Evaluation]", 1},
                                      {"Global error[bodyPart]", 1},
                                      {"Global error[type]", 1},
                                      {"Global evaluation", 1},
                                  }));
  const AnnotatedPhase* evaluation = Find(*doc, "Global evaluation", "Incorrect");
  ASSERT_NE(evaluation, nullptr);
  EXPECT_EQ(evaluation->end_us, 20'000'000);
  EXPECT_NE(Find(*doc, "Global error[bodyPart]", "BothArms"), nullptr);
}

TEST(AnvilReader, Cmu06FileHasTheDribbleAndHandTracks) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  auto doc = ReadAnvilFile((data / "annotations/cmu06/anvil/006_02.anvil").string());
  ASSERT_TRUE(doc.ok()) << doc.status().ToString();
  EXPECT_EQ(doc->annotations.channels, (std::vector<std::string>{"Dribble", "Hand", "Action"}));
  EXPECT_EQ(CountByChannel(*doc), (std::map<std::string, size_t>{{"Dribble", 10}, {"Hand", 10}}));
  const AnnotatedPhase* first = Find(*doc, "Dribble", "ForwardD");
  ASSERT_NE(first, nullptr);
  EXPECT_EQ(first->start_us, 150'000);
  EXPECT_EQ(first->end_us, 828'000);
}

TEST(AnvilReader, MissingSpecAndBadReferencesAreClearErrors) {
  TempDir dir;
  WriteFileOrDie(dir / "lonely.anvil",
                 "<annotation><head><specification src=\"D:/x/none.xml\"/>"
                 "</head><body/></annotation>");
  auto missing = ReadAnvilFile((dir / "lonely.anvil").string());
  ASSERT_FALSE(missing.ok());
  EXPECT_TRUE(missing.status().IsNotFound());
  EXPECT_NE(missing.status().message().find("none.xml"), std::string_view::npos);

  WriteFileOrDie(dir / "spec.xml", kSpec);
  WriteFileOrDie(dir / "bad.anvil",
                 "<annotation><head><specification src=\"spec.xml\"/></head><body>"
                 "<track name=\"words\" type=\"primary\"><el index=\"0\" start=\"0\" end=\"1\"/>"
                 "</track><track name=\"mood\" type=\"singleton\"><el index=\"0\" ref=\"7\"/>"
                 "</track></body></annotation>");
  auto bad_ref = ReadAnvilFile((dir / "bad.anvil").string());
  ASSERT_FALSE(bad_ref.ok());
  EXPECT_NE(bad_ref.status().message().find("track 'mood': refers to element 7"),
            std::string_view::npos)
      << bad_ref.status().ToString();

  WriteFileOrDie(dir / "bad_time.anvil",
                 "<annotation><head><specification src=\"spec.xml\"/></head><body>\n"
                 "<track name=\"words\" type=\"primary\"><el index=\"0\" start=\"soon\" end=\"1\"/>"
                 "</track></body></annotation>");
  auto bad_time = ReadAnvilFile((dir / "bad_time.anvil").string());
  ASSERT_FALSE(bad_time.ok());
  EXPECT_NE(bad_time.status().message().find("bad_time.anvil:2:"), std::string_view::npos)
      << bad_time.status().ToString();
  EXPECT_NE(bad_time.status().message().find("start 'soon'"), std::string_view::npos);
}

TEST(AnvilReader, AnElementEndingBeforeItStartsIsRefused) {
  TempDir dir;
  WriteFileOrDie(dir / "spec.xml", kSpec);
  WriteFileOrDie(dir / "reversed.anvil",
                 "<annotation><head><specification src=\"spec.xml\"/></head><body>"
                 "<track name=\"words\" type=\"primary\">"
                 "<el index=\"0\" start=\"0\" end=\"1\"/>"
                 "<el index=\"1\" start=\"2\" end=\"1.5\"/></track></body></annotation>");
  auto reversed = ReadAnvilFile((dir / "reversed.anvil").string());
  ASSERT_FALSE(reversed.ok()) << "reversed interval accepted (swapped?)";
  EXPECT_NE(reversed.status().message().find(
                "reversed.anvil: track 'words': element 1 ends before it starts "
                "(1500000 us < 2000000 us)"),
            std::string_view::npos)
      << reversed.status().ToString();
}

}  // namespace
}  // namespace mocapdb
