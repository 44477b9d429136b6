// Fuzzes the ANVIL reader and its specification reader. The input is the
// .anvil text, optionally followed by kSpecSeparator and the text of the
// specification it names (scripts/fuzz makes seeds of that shape, with the
// src rewritten to "spec.xml"); without a separator a fixed small spec is
// used. Any bytes must give a document or a clean Status, never a crash, a
// sanitizer report, a hang or unbounded memory. A document it returns keeps
// the reader's promises: start <= end for every phase, and every phase's
// channel is a track name, possibly qualified as "Track[attribute]".
#include <stdlib.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "annotation/anvil_reader.h"

namespace {

constexpr std::string_view kSpecSeparator = "\n<!--mocapdb-fuzz-spec-->\n";
constexpr std::string_view kDefaultSpec =
    "<annotation-spec><body>"
    "<track-spec name=\"Dribble\" type=\"primary\"><attribute name=\"phase\"/></track-spec>"
    "<track-spec name=\"Hand\" type=\"span\" ref=\"Dribble\"><attribute name=\"hand\"/>"
    "<attribute name=\"side\"/></track-spec>"
    "<group name=\"g\"><track-spec name=\"sub\" type=\"subdivision\" ref=\"Dribble\"/></group>"
    "</body></annotation-spec>";

std::filesystem::path* folder = nullptr;

void RemoveFolder() {
  std::error_code ignored;
  std::filesystem::remove_all(*folder, ignored);
}

bool WriteSpec(std::string_view text) {
  FILE* file = std::fopen((*folder / "spec.xml").c_str(), "wb");
  if (file == nullptr) return false;
  const bool ok = std::fwrite(text.data(), 1, text.size(), file) == text.size();
  return std::fclose(file) == 0 && ok;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  std::string pattern = (std::filesystem::temp_directory_path() / "anvil-fuzz-XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr) abort();
  folder = new std::filesystem::path(pattern);
  atexit(RemoveFolder);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const size_t separator = input.find(kSpecSeparator);
  const std::string_view anvil = input.substr(0, separator);
  const std::string_view spec = separator == std::string_view::npos
                                    ? kDefaultSpec
                                    : input.substr(separator + kSpecSeparator.size());
  if (!WriteSpec(spec)) abort();
  auto result = mocapdb::ReadAnvil(std::span(anvil.data(), anvil.size()), "fuzz.anvil", *folder);
  if (!result.ok()) {
    if (result.status().message().empty()) __builtin_trap();
    return 0;
  }
  for (const mocapdb::AnnotatedPhase& phase : result->annotations.phases) {
    if (phase.start_us > phase.end_us) __builtin_trap();
    bool known = false;
    for (const mocapdb::AnvilTrack& track : result->tracks) {
      const std::string_view channel = phase.channel;
      known = known || channel == track.name ||
              (channel.starts_with(track.name) && channel.size() > track.name.size() + 2 &&
               channel[track.name.size()] == '[' && channel.back() == ']');
    }
    if (!known) __builtin_trap();
  }
  return 0;
}
