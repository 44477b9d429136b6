// Hostile and broken XML: each is refused with a clear error, in bounded time
// and memory, without touching the network or the file system. The files are
// generated here; none is committed.
#include <gtest/gtest.h>

#include <string>

#include "annotation/elan_reader.h"
#include "annotation/xml_parser.h"

namespace mocapdb {
namespace {

const char kHeader[] = R"(<?xml version="1.0" encoding="UTF-8"?>)";

std::string ElanWith(const std::string& tier_body) {
  return std::string(kHeader) +
         R"(<ANNOTATION_DOCUMENT FORMAT="3.0"><HEADER TIME_UNITS="milliseconds"/>)"
         R"(<TIME_ORDER><TIME_SLOT TIME_SLOT_ID="ts1" TIME_VALUE="0"/>)"
         R"(<TIME_SLOT TIME_SLOT_ID="ts2" TIME_VALUE="10"/></TIME_ORDER>)"
         R"(<TIER TIER_ID="t" LINGUISTIC_TYPE_REF="x">)" +
         tier_body + "</TIER></ANNOTATION_DOCUMENT>";
}

std::string Annotation(const std::string& value) {
  return R"(<ANNOTATION><ALIGNABLE_ANNOTATION ANNOTATION_ID="a1" TIME_SLOT_REF1="ts1")"
         R"( TIME_SLOT_REF2="ts2"><ANNOTATION_VALUE>)" +
         value + "</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION>";
}

std::string ErrorOf(const std::string& bytes) {
  auto doc = ReadElan(bytes, "hostile.eaf");
  EXPECT_FALSE(doc.ok());
  if (doc.ok()) return "";
  EXPECT_TRUE(doc.status().IsInvalidArgument()) << doc.status().ToString();
  EXPECT_EQ(doc.status().message().rfind("hostile.eaf:", 0), 0u) << doc.status().ToString();
  return std::string(doc.status().message());
}

TEST(HostileXml, BillionLaughsIsRefused) {
  std::string dtd = "<!DOCTYPE ANNOTATION_DOCUMENT [<!ENTITY lol0 \"lol\">";
  for (int i = 1; i <= 9; ++i) {
    dtd += "<!ENTITY lol" + std::to_string(i) + " \"";
    for (int j = 0; j < 10; ++j) dtd += "&lol" + std::to_string(i - 1) + ";";
    dtd += "\">";
  }
  dtd += "]>";
  std::string doc = ElanWith(Annotation("&lol9;"));
  doc.insert(std::string(kHeader).size(), dtd);
  const std::string error = ErrorOf(doc);
  EXPECT_NE(error.find("xpansion"), std::string::npos) << error;
}

TEST(HostileXml, ExternalEntityIsRefusedAndNeverRead) {
  std::string doc = ElanWith(Annotation("&secret;"));
  doc.insert(std::string(kHeader).size(),
             "<!DOCTYPE ANNOTATION_DOCUMENT [<!ENTITY secret SYSTEM \"file:///etc/passwd\">]>");
  const std::string error = ErrorOf(doc);
  EXPECT_NE(error.find("external entity 'secret'"), std::string::npos) << error;
  EXPECT_EQ(error.find("root:"), std::string::npos);
}

TEST(HostileXml, ExternalDtdAndSchemaAreNotFetched) {
  std::string doc = ElanWith(Annotation("ok"));
  doc.insert(std::string(kHeader).size(),
             "<!DOCTYPE ANNOTATION_DOCUMENT SYSTEM \"http://192.0.2.1/evil.dtd\">");
  doc.replace(doc.find("FORMAT=\"3.0\""), 12,
              "FORMAT=\"3.0\" xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
              "xsi:noNamespaceSchemaLocation=\"http://192.0.2.1/EAFv3.0.xsd\"");
  auto parsed = ReadElan(doc, "offline.eaf");
  ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
  EXPECT_EQ(parsed->annotations.phases.size(), 1u);
}

TEST(HostileXml, DeepNestingIsRefused) {
  std::string doc = std::string(kHeader) + "<ANNOTATION_DOCUMENT>";
  for (int i = 0; i < 200000; ++i) doc += "<a>";
  for (int i = 0; i < 200000; ++i) doc += "</a>";
  doc += "</ANNOTATION_DOCUMENT>";
  EXPECT_NE(ErrorOf(doc).find("nested deeper than"), std::string::npos);
}

TEST(HostileXml, HugeValuesAreRefused) {
  const std::string huge(8 << 20, 'x');
  EXPECT_NE(ErrorOf(ElanWith(Annotation(huge))).find("text longer than"), std::string::npos);
  std::string attribute = ElanWith(Annotation("v"));
  attribute.replace(attribute.find("ANNOTATION_ID=\"a1\""), 18, "ANNOTATION_ID=\"" + huge + "\"");
  EXPECT_NE(ErrorOf(attribute).find("attribute value longer than"), std::string::npos);
}

TEST(HostileXml, InvalidUtf8IsRefused) {
  for (const char* bad : {"\xC3\x28", "\xE2\x82", "\xFF", "\xED\xA0\x80", "\xF8\x88\x80\x80\x80"}) {
    ErrorOf(ElanWith(Annotation(std::string("ok") + bad + "ok")));
  }
}

TEST(HostileXml, TruncationAtAnyPointIsAnError) {
  const std::string whole = ElanWith(Annotation("value"));
  ASSERT_TRUE(ReadElan(whole, "whole.eaf").ok());
  for (size_t n = 0; n + 1 < whole.size(); n += 7) {
    auto doc = ReadElan(std::string_view(whole).substr(0, n), "hostile.eaf");
    EXPECT_FALSE(doc.ok()) << "truncated at " << n;
  }
}

TEST(HostileXml, GarbageIsAnError) {
  EXPECT_FALSE(ReadElan(std::string("\0\0\0\0garbage", 11), "hostile.eaf").ok());
  EXPECT_FALSE(ReadElan("", "hostile.eaf").ok());
  EXPECT_FALSE(ReadElan("<ANNOTATION_DOCUMENT><a></b></ANNOTATION_DOCUMENT>", "hostile.eaf").ok());
}

}  // namespace
}  // namespace mocapdb
