#include "annotation/elan_reader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "tests/test_support.h"

namespace mocapdb {
namespace {

const ElanTier* FindTier(const ElanDocument& doc, const std::string& id) {
  for (const ElanTier& tier : doc.tiers) {
    if (tier.id == id) return &tier;
  }
  return nullptr;
}

std::vector<const AnnotatedPhase*> PhasesOf(const ElanDocument& doc, const std::string& tier) {
  std::vector<const AnnotatedPhase*> phases;
  for (const AnnotatedPhase& p : doc.annotations.phases) {
    if (p.channel == tier) phases.push_back(&p);
  }
  return phases;
}

Result<ElanDocument> Parse(const std::string& text) { return ReadElan(text, "test.eaf"); }

// A small EAF with the tier kinds of ELAN, tiers listed children first.
std::string Document(const std::string& tiers, const std::string& slots) {
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<ANNOTATION_DOCUMENT FORMAT="3.0" VERSION="3.0"
    xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
    xsi:noNamespaceSchemaLocation="http://www.mpi.nl/tools/elan/EAFv3.0.xsd">
  <HEADER MEDIA_FILE="" TIME_UNITS="milliseconds"/>
  <TIME_ORDER>)" +
         slots + "</TIME_ORDER>" + tiers + R"(
  <LINGUISTIC_TYPE LINGUISTIC_TYPE_ID="top" TIME_ALIGNABLE="true"/>
  <LINGUISTIC_TYPE CONSTRAINTS="Time_Subdivision" LINGUISTIC_TYPE_ID="timesub"/>
  <LINGUISTIC_TYPE CONSTRAINTS="Symbolic_Subdivision" LINGUISTIC_TYPE_ID="symsub"/>
  <LINGUISTIC_TYPE CONSTRAINTS="Symbolic_Association" LINGUISTIC_TYPE_ID="assoc"/>
</ANNOTATION_DOCUMENT>)";
}

TEST(ElanReader, Sample30HasEveryTierAnnotationAndInterpolatedSlot) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  auto doc = ReadElanFile((data / "eaf/sample_3.0.eaf").string());
  ASSERT_TRUE(doc.ok()) << doc.status().ToString();
  EXPECT_EQ(doc->format, "3.0");
  EXPECT_EQ(doc->tiers.size(), 6u);
  EXPECT_EQ(doc->aligned_count, 4788u);
  EXPECT_EQ(doc->reference_count, 3990u);
  EXPECT_EQ(doc->annotations.phases.size(), 4788u + 3990u);
  EXPECT_EQ(doc->time_slot_count, 7182u);
  EXPECT_EQ(doc->unaligned_slot_count, 1572u);
  EXPECT_EQ(doc->interpolated_slot_count, 1572u);
  std::map<std::string, std::string> constraints;
  for (const ElanTier& tier : doc->tiers) constraints[tier.id] = tier.constraint;
  EXPECT_EQ(constraints["words-timesub"], "Time_Subdivision");
  EXPECT_EQ(constraints["words-symsub"], "Symbolic_Subdivision");
  EXPECT_EQ(constraints["gest_included"], "Included_In");
  EXPECT_EQ(constraints["words-pos"], "Symbolic_Association");
  EXPECT_EQ(FindTier(*doc, "words-pos")->parent, "words-symsub");
}

TEST(ElanReader, UnalignedSlotsSplitTheChainEvenly) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  auto doc = ReadElanFile((data / "eaf/sample_3.0.eaf").string());
  ASSERT_TRUE(doc.ok()) << doc.status().ToString();
  // The third sentence (8000-11000 ms) has five words on words-timesub, the
  // four boundaries between them unaligned: ELAN puts them at 8600, 9200,
  // 9800 and 10400 ms.
  const auto words = PhasesOf(*doc, "words-timesub");
  std::vector<int64_t> starts;
  for (const AnnotatedPhase* p : words) {
    if (p->start_us >= 8'000'000 && p->end_us <= 11'000'000) starts.push_back(p->start_us);
  }
  ASSERT_EQ(starts.size(), 5u);
  EXPECT_EQ(starts, (std::vector<int64_t>{8'000'000, 8'600'000, 9'200'000, 9'800'000, 10'400'000}));
}

TEST(ElanReader, SymbolicSubdivisionsAndTheirAssociationsShareTheParentSpan) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  auto doc = ReadElanFile((data / "eaf/sample_3.0.eaf").string());
  ASSERT_TRUE(doc.ok()) << doc.status().ToString();
  // Sentence a1 (2000-5000 ms) has five symbolic words: 600 ms each, in
  // PREVIOUS_ANNOTATION order; their parts of speech (a chain of two
  // references) take the same spans.
  const auto words = PhasesOf(*doc, "words-symsub");
  ASSERT_GE(words.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(words[i]->start_us, 2'000'000 + i * 600'000) << i;
    EXPECT_EQ(words[i]->end_us, 2'600'000 + i * 600'000) << i;
  }
  EXPECT_EQ(words[0]->value, "The");
  const auto pos = PhasesOf(*doc, "words-pos");
  ASSERT_FALSE(pos.empty());
  EXPECT_EQ(pos[0]->start_us, 2'000'000);
  EXPECT_EQ(pos[0]->end_us, 2'600'000);
}

TEST(ElanReader, Sample27AndPoio23AreRead) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  auto sample27 = ReadElanFile((data / "eaf/sample_2.7.eaf").string());
  ASSERT_TRUE(sample27.ok()) << sample27.status().ToString();
  EXPECT_EQ(sample27->tiers.size(), 6u);
  EXPECT_EQ(sample27->aligned_count, 4788u);
  EXPECT_EQ(sample27->reference_count, 3990u);
  auto poio = ReadElanFile((data / "eaf/poio_example_v2.3.eaf").string());
  ASSERT_TRUE(poio.ok()) << poio.status().ToString();
  EXPECT_EQ(poio->format, "2.3");
  EXPECT_EQ(poio->tiers.size(), 11u);
  EXPECT_EQ(poio->aligned_count, 183u);
  EXPECT_EQ(poio->reference_count, 132u);
  EXPECT_EQ(poio->interpolated_slot_count, poio->unaligned_slot_count);
  for (const AnnotatedPhase& p : poio->annotations.phases) EXPECT_LE(p.start_us, p.end_us);
}

TEST(ElanReader, Cmu06FilesHaveTheDribbleAndHandTiers) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  auto doc = ReadElanFile((data / "annotations/cmu06/eaf/006_02.eaf").string());
  ASSERT_TRUE(doc.ok()) << doc.status().ToString();
  EXPECT_EQ(doc->annotations.channels, (std::vector<std::string>{"Dribble", "Hand", "Action"}));
  EXPECT_EQ(FindTier(*doc, "Hand")->parent, "Dribble");
  EXPECT_EQ(FindTier(*doc, "Hand")->constraint, "Included_In");
  const auto dribble = PhasesOf(*doc, "Dribble");
  ASSERT_FALSE(dribble.empty());
  EXPECT_EQ(dribble[0]->value, "ForwardD");
  EXPECT_EQ(dribble[0]->start_us, 150'000);
  EXPECT_EQ(dribble[0]->end_us, 828'000);
}

TEST(ElanReader, ParentsAreResolvedAfterAllTiersAndValuesKeptVerbatim) {
  const std::string tiers = R"(
  <TIER LINGUISTIC_TYPE_REF="assoc" PARENT_REF="words" TIER_ID="gloss">
    <ANNOTATION><REF_ANNOTATION ANNOTATION_ID="a5" ANNOTATION_REF="a3">
      <ANNOTATION_VALUE> leading space</ANNOTATION_VALUE></REF_ANNOTATION></ANNOTATION>
  </TIER>
  <TIER LINGUISTIC_TYPE_REF="symsub" PARENT_REF="sentence" TIER_ID="words">
    <ANNOTATION><REF_ANNOTATION ANNOTATION_ID="a4" ANNOTATION_REF="a1" PREVIOUS_ANNOTATION="a3">
      <ANNOTATION_VALUE>second</ANNOTATION_VALUE></REF_ANNOTATION></ANNOTATION>
    <ANNOTATION><REF_ANNOTATION ANNOTATION_ID="a3" ANNOTATION_REF="a1">
      <ANNOTATION_VALUE>first &amp; ünïcode</ANNOTATION_VALUE></REF_ANNOTATION></ANNOTATION>
  </TIER>
  <TIER LINGUISTIC_TYPE_REF="top" TIER_ID="sentence">
    <ANNOTATION><ALIGNABLE_ANNOTATION ANNOTATION_ID="a1" TIME_SLOT_REF1="ts1" TIME_SLOT_REF2="ts2">
      <ANNOTATION_VALUE></ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION>
  </TIER>)";
  auto doc = Parse(Document(tiers, R"(<TIME_SLOT TIME_SLOT_ID="ts1" TIME_VALUE="1000"/>
      <TIME_SLOT TIME_SLOT_ID="ts2" TIME_VALUE="2000"/>)"));
  ASSERT_TRUE(doc.ok()) << doc.status().ToString();
  ASSERT_EQ(doc->annotations.phases.size(), 4u);
  const auto words = PhasesOf(*doc, "words");
  // File order is second, first; PREVIOUS_ANNOTATION puts "first" first.
  EXPECT_EQ(words[0]->value, "second");
  EXPECT_EQ(words[0]->start_us, 1'500'000);
  EXPECT_EQ(words[1]->value, "first & ünïcode");
  EXPECT_EQ(words[1]->start_us, 1'000'000);
  EXPECT_EQ(words[1]->end_us, 1'500'000);
  const auto gloss = PhasesOf(*doc, "gloss");
  EXPECT_EQ(gloss[0]->value, " leading space");
  EXPECT_EQ(gloss[0]->start_us, 1'000'000);
  EXPECT_EQ(gloss[0]->end_us, 1'500'000);
  EXPECT_EQ(PhasesOf(*doc, "sentence")[0]->value, "");
}

TEST(ElanReader, InterpolationFollowsTheChainNotTheDocumentOrder) {
  // The unaligned slots are listed before the aligned ones in TIME_ORDER and
  // out of chain order: ts4 is the first boundary, ts3 the second.
  const std::string slots = R"(<TIME_SLOT TIME_SLOT_ID="ts3"/><TIME_SLOT TIME_SLOT_ID="ts4"/>
      <TIME_SLOT TIME_SLOT_ID="ts1" TIME_VALUE="0"/><TIME_SLOT TIME_SLOT_ID="ts2" TIME_VALUE="900"/>)";
  const std::string tiers = R"(
  <TIER LINGUISTIC_TYPE_REF="top" TIER_ID="parent">
    <ANNOTATION><ALIGNABLE_ANNOTATION ANNOTATION_ID="a1" TIME_SLOT_REF1="ts1" TIME_SLOT_REF2="ts2">
      <ANNOTATION_VALUE>p</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION>
  </TIER>
  <TIER LINGUISTIC_TYPE_REF="timesub" PARENT_REF="parent" TIER_ID="child">
    <ANNOTATION><ALIGNABLE_ANNOTATION ANNOTATION_ID="a4" TIME_SLOT_REF1="ts3" TIME_SLOT_REF2="ts2">
      <ANNOTATION_VALUE>c</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION>
    <ANNOTATION><ALIGNABLE_ANNOTATION ANNOTATION_ID="a2" TIME_SLOT_REF1="ts1" TIME_SLOT_REF2="ts4">
      <ANNOTATION_VALUE>a</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION>
    <ANNOTATION><ALIGNABLE_ANNOTATION ANNOTATION_ID="a3" TIME_SLOT_REF1="ts4" TIME_SLOT_REF2="ts3">
      <ANNOTATION_VALUE>b</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION>
  </TIER>)";
  auto doc = Parse(Document(tiers, slots));
  ASSERT_TRUE(doc.ok()) << doc.status().ToString();
  EXPECT_EQ(doc->interpolated_slot_count, 2u);
  const auto child = PhasesOf(*doc, "child");
  ASSERT_EQ(child.size(), 3u);
  EXPECT_EQ(child[0]->start_us, 600'000);  // c
  EXPECT_EQ(child[1]->end_us, 300'000);    // a
  EXPECT_EQ(child[2]->start_us, 300'000);  // b
  EXPECT_EQ(child[2]->end_us, 600'000);
}

TEST(ElanReader, AnAnnotationEndingBeforeItStartsIsRefused) {
  const std::string slots = R"(<TIME_SLOT TIME_SLOT_ID="ts1" TIME_VALUE="900"/>
      <TIME_SLOT TIME_SLOT_ID="ts2" TIME_VALUE="500"/>)";
  const std::string tiers = R"(
  <TIER LINGUISTIC_TYPE_REF="top" TIER_ID="t">
    <ANNOTATION><ALIGNABLE_ANNOTATION ANNOTATION_ID="a12" TIME_SLOT_REF1="ts1" TIME_SLOT_REF2="ts2">
      <ANNOTATION_VALUE>v</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION>
  </TIER>)";
  auto doc = Parse(Document(tiers, slots));
  ASSERT_FALSE(doc.ok()) << "reversed interval accepted (swapped?)";
  EXPECT_EQ(doc.status().message(),
            "test.eaf: annotation 'a12' ends before it starts (500 ms < 900 ms)");
  // A point is an interval like any other.
  const std::string point = R"(<TIME_SLOT TIME_SLOT_ID="ts1" TIME_VALUE="500"/>
      <TIME_SLOT TIME_SLOT_ID="ts2" TIME_VALUE="500"/>)";
  EXPECT_TRUE(Parse(Document(tiers, point)).ok());
}

TEST(ElanReader, BrokenStructureIsAClearError) {
  const std::string slots = R"(<TIME_SLOT TIME_SLOT_ID="ts1" TIME_VALUE="0"/>)";
  const auto error_of = [&](const std::string& tiers) {
    auto doc = Parse(Document(tiers, slots));
    EXPECT_FALSE(doc.ok());
    return doc.ok() ? std::string() : std::string(doc.status().message());
  };
  EXPECT_NE(error_of(R"(<TIER TIER_ID="a" PARENT_REF="nobody" LINGUISTIC_TYPE_REF="top"/>)")
                .find("PARENT_REF 'nobody' names no tier"),
            std::string::npos);
  EXPECT_NE(error_of(R"(<TIER TIER_ID="a" PARENT_REF="b" LINGUISTIC_TYPE_REF="top"/>
                        <TIER TIER_ID="b" PARENT_REF="a" LINGUISTIC_TYPE_REF="top"/>)")
                .find("forms a cycle"),
            std::string::npos);
  EXPECT_NE(error_of(R"(<TIER TIER_ID="a" LINGUISTIC_TYPE_REF="top"><ANNOTATION>
      <ALIGNABLE_ANNOTATION ANNOTATION_ID="x" TIME_SLOT_REF1="ts1" TIME_SLOT_REF2="ts9">
      </ALIGNABLE_ANNOTATION></ANNOTATION></TIER>)")
                .find("test.eaf:7:"),
            std::string::npos);
  EXPECT_NE(error_of(R"(<TIER TIER_ID="a" LINGUISTIC_TYPE_REF="top"><ANNOTATION>
      <REF_ANNOTATION ANNOTATION_ID="x" ANNOTATION_REF="y"/></ANNOTATION></TIER>)")
                .find("ANNOTATION_REF 'y' names no annotation"),
            std::string::npos);
  EXPECT_NE(error_of(R"(<TIER TIER_ID="a" LINGUISTIC_TYPE_REF="top"><ANNOTATION>
      <REF_ANNOTATION ANNOTATION_ID="x" ANNOTATION_REF="y"/></ANNOTATION><ANNOTATION>
      <REF_ANNOTATION ANNOTATION_ID="y" ANNOTATION_REF="x"/></ANNOTATION></TIER>)")
                .find("forms a cycle"),
            std::string::npos);
  auto not_elan = Parse("<annotation/>");
  ASSERT_FALSE(not_elan.ok());
  EXPECT_NE(not_elan.status().message().find("not an ELAN file"), std::string_view::npos);
}

}  // namespace
}  // namespace mocapdb
