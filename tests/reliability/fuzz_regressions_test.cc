// Every input a fuzz target (tests/fuzz) found a problem with, reduced by
// hand to what triggers it, and what must happen instead.
#include <gtest/gtest.h>

#include <string>

#include "annotation/anvil_reader.h"
#include "tests/support/reliability_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

constexpr char kAnvilSpec[] =
    "<annotation-spec><body><track-spec name=\"A\" type=\"primary\"><attribute name=\"x\"/>"
    "</track-spec></body></annotation-spec>";

// anvil_reader_fuzz, crash-d7a82c30: a <track> (or an <el>) opened inside an
// <attribute> left the reader "inside an attribute" of a track that had no
// element yet; the next text was appended to elements.back() of an empty
// vector (undefined behaviour, a crash in Release).
TEST(FuzzRegressions, AnvilTrackOrElementInsideAnAttributeIsNotACrash) {
  ScratchDir scratch;
  WriteFileOrDie(scratch / "spec.xml", kAnvilSpec);
  const std::string head =
      "<annotation><head><specification src=\"spec.xml\"/></head><body>"
      "<track name=\"A\" type=\"primary\"><el index=\"0\" start=\"0\" end=\"1\">"
      "<attribute name=\"x\">v";
  const std::string tail = "</attribute></el></track></body></annotation>";
  for (const std::string inner :
       {"<track name=\"B\" type=\"primary\">text</track>",
        "<el index=\"1\" start=\"0\" end=\"1\">text</el>",
        "<track name=\"B\" type=\"primary\"><el index=\"0\" start=\"0\" end=\"1\">text</el>"
        "</track>"}) {
    const std::string text = head + inner + tail;
    auto document = ReadAnvil(text, "nested.anvil", scratch.path());
    ASSERT_TRUE(document.ok()) << document.status().ToString();
    bool outer_found = false;
    for (const AnnotatedPhase& phase : document->annotations.phases) {
      EXPECT_LE(phase.start_us, phase.end_us);
      EXPECT_EQ(phase.value.find("text"), std::string::npos)
          << "the text of a misplaced element became a value: " << phase.value;
      outer_found = outer_found || (phase.channel == "A" && phase.value == "v");
    }
    EXPECT_TRUE(outer_found) << inner;
  }
}

}  // namespace
}  // namespace mocapdb::testing
