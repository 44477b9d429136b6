// The offline form of an annotation file, whatever its format: the phases it
// defines, each a value on a channel over a time interval. ELAN and ANVIL
// readers produce it; the PhaseIndexBuilder consumes it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace mocapdb {

struct AnnotatedPhase {
  std::string channel;   // ELAN tier id, ANVIL track name (or "Track[attribute]")
  std::string value;     // may be empty
  int64_t start_us = 0;  // microseconds from the media start; start_us <= end_us
  int64_t end_us = 0;
};

struct Annotations {
  std::vector<std::string> channels;   // every channel of the file, in file order
  std::vector<AnnotatedPhase> phases;  // in file order
};

}  // namespace mocapdb
