#include "interchange/zip_writer.h"

#include <array>
#include <limits>

namespace mocapdb::interchange {
namespace {

constexpr std::array<uint32_t, 256> MakeCrcTable() {
  std::array<uint32_t, 256> table{};
  for (uint32_t n = 0; n < 256; ++n) {
    uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[n] = c;
  }
  return table;
}
constexpr std::array<uint32_t, 256> kCrcTable = MakeCrcTable();

void Put16(std::string* out, uint64_t value) {
  out->push_back(static_cast<char>(value & 0xFF));
  out->push_back(static_cast<char>((value >> 8) & 0xFF));
}
void Put32(std::string* out, uint64_t value) {
  Put16(out, value & 0xFFFF);
  Put16(out, (value >> 16) & 0xFFFF);
}

// 1980-01-01 00:00 in MS-DOS time and date: a fixed stamp keeps archives reproducible.
constexpr uint16_t kDosTime = 0;
constexpr uint16_t kDosDate = (0 << 9) | (1 << 5) | 1;

}  // namespace

uint32_t Crc32(std::string_view bytes) {
  uint32_t c = 0xFFFFFFFFu;
  for (unsigned char byte : bytes) c = kCrcTable[(c ^ byte) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

void ZipWriter::Add(std::string name, std::string_view bytes) {
  Entry entry{std::move(name), Crc32(bytes), bytes.size(), archive_.size()};
  Put32(&archive_, 0x04034b50);  // local file header
  Put16(&archive_, 20);          // version needed: 2.0
  Put16(&archive_, 0);           // flags
  Put16(&archive_, 0);           // method: stored
  Put16(&archive_, kDosTime);
  Put16(&archive_, kDosDate);
  Put32(&archive_, entry.crc);
  Put32(&archive_, entry.size);  // compressed size
  Put32(&archive_, entry.size);  // uncompressed size
  Put16(&archive_, entry.name.size());
  Put16(&archive_, 0);  // extra field length
  archive_ += entry.name;
  archive_.append(bytes);
  entries_.push_back(std::move(entry));
}

Result<std::string> ZipWriter::Finish() {
  const uint64_t directory_offset = archive_.size();
  if (directory_offset > std::numeric_limits<uint32_t>::max() || entries_.size() > 0xFFFF) {
    return Status::InvalidArgument("an npz without ZIP64 holds at most 4 GiB and 65,535 arrays");
  }
  for (const Entry& entry : entries_) {
    Put32(&archive_, 0x02014b50);  // central directory header
    Put16(&archive_, 20);          // made by: 2.0, MS-DOS attributes
    Put16(&archive_, 20);
    Put16(&archive_, 0);
    Put16(&archive_, 0);
    Put16(&archive_, kDosTime);
    Put16(&archive_, kDosDate);
    Put32(&archive_, entry.crc);
    Put32(&archive_, entry.size);
    Put32(&archive_, entry.size);
    Put16(&archive_, entry.name.size());
    Put16(&archive_, 0);  // extra
    Put16(&archive_, 0);  // comment
    Put16(&archive_, 0);  // disk number
    Put16(&archive_, 0);  // internal attributes
    Put32(&archive_, 0);  // external attributes
    Put32(&archive_, entry.offset);
    archive_ += entry.name;
  }
  const uint64_t directory_size = archive_.size() - directory_offset;
  if (archive_.size() > std::numeric_limits<uint32_t>::max()) {
    return Status::InvalidArgument("an npz without ZIP64 holds at most 4 GiB");
  }
  Put32(&archive_, 0x06054b50);  // end of central directory
  Put16(&archive_, 0);
  Put16(&archive_, 0);
  Put16(&archive_, entries_.size());
  Put16(&archive_, entries_.size());
  Put32(&archive_, directory_size);
  Put32(&archive_, directory_offset);
  Put16(&archive_, 0);  // comment length
  return std::move(archive_);
}

}  // namespace mocapdb::interchange
