// Fuzzes the ELAN reader (and the hardened Xerces SAX layer under it): any
// bytes must give a document or a clean Status, never a crash, a sanitizer
// report, a network access, a hang or unbounded memory. A document it returns
// keeps the reader's promises (query/annotation.h): start <= end for every
// phase, and every phase's channel is one of the document's channels.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>

#include "annotation/elan_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto result = mocapdb::ReadElan(std::span(reinterpret_cast<const char*>(data), size), "fuzz.eaf");
  if (!result.ok()) {
    if (result.status().message().empty()) __builtin_trap();
    return 0;
  }
  const mocapdb::Annotations& annotations = result->annotations;
  for (const mocapdb::AnnotatedPhase& phase : annotations.phases) {
    if (phase.start_us > phase.end_us) __builtin_trap();
    if (std::find(annotations.channels.begin(), annotations.channels.end(), phase.channel) ==
        annotations.channels.end()) {
      __builtin_trap();
    }
  }
  if (result->aligned_count + result->reference_count != annotations.phases.size()) {
    __builtin_trap();
  }
  return 0;
}
