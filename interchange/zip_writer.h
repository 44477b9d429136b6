// A minimal zip archive writer: stored entries (no compression), CRC-32 and
// sizes in each local header, no ZIP64 (APPNOTE.TXT 6.3). Enough for numpy's
// .npz, which zipfile reads.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/status.h"

namespace mocapdb::interchange {

// CRC-32 (IEEE 802.3, reflected, as zip and zlib compute it).
uint32_t Crc32(std::string_view bytes);

class ZipWriter {
 public:
  // Appends an entry. REQUIRES: `name` is not empty and not already added.
  void Add(std::string name, std::string_view bytes);
  // The archive; InvalidArgument past zip's 4 GiB or 65,535-entry limits.
  Result<std::string> Finish();

 private:
  struct Entry {
    std::string name;
    uint32_t crc = 0;
    uint64_t size = 0;
    uint64_t offset = 0;
  };
  std::vector<Entry> entries_;
  std::string archive_;
};

}  // namespace mocapdb::interchange
