// Reading, choosing and writing the two superblock slots (spec/format.md
// sections 3.1, 6.1 and 7.2). Internal to engine/.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "engine/file_io.h"
#include "format/file_format.h"
#include "mocapdb/status.h"

namespace mocapdb::internal {

// The outcome of reading both slots.
struct SuperblockChoice {
  std::optional<file_format::Superblock> chosen;
  // One line per slot that was not chosen and held something (is not all
  // zero): damaged, or sound but unusable, with the reason and, where it
  // follows, the generation lost. Every line is damage Check reports.
  std::vector<std::string> rejections;
  // A rejected slot held, or may have held, a generation newer than the chosen
  // one (spec 6.1): a writer must not write over it without an explicit repair.
  bool newer_state_rejected = false;
  // Set when no slot is usable: the error to report.
  Status error;
};

// Reads both slots of `file` (whose size was `file_size` before the reads;
// the size is taken again after them, as a writer may commit meanwhile) and
// picks the newest usable one. Only the superblocks are checked here (magic,
// checksum, version, bounds of file_end and of the table references); the
// caller verifies the tables it needs.
SuperblockChoice ChooseSuperblock(const File& file, uint64_t file_size);

// Where the slots are read from: a local file, or the fetched head of a file read by URL.
struct SuperblockSource {
  std::string path;
  std::function<Result<size_t>(uint64_t offset, void* buffer, size_t length)> read_up_to;
  std::function<Result<uint64_t>()> size;
};
SuperblockChoice ChooseSuperblock(const SuperblockSource& source, uint64_t file_size);

// Checks one decoded superblock against the file size; the error names `slot_offset`.
Status ValidateSuperblock(const file_format::Superblock& sb, uint64_t file_size,
                          const std::string& path, uint64_t slot_offset);

// Fills magic, version, size and checksum of `sb` (its other fields set by the caller).
void SealSuperblock(file_format::Superblock* sb);
// The slot offset of a generation: (generation % 2) * 4096.
inline uint64_t SlotOffset(uint64_t generation) {
  return (generation % file_format::kSuperblockSlots) * file_format::kSuperblockSlotSize;
}
// Writes `sb` (sealed) into its generation's slot as one 4096-byte write.
Status WriteSuperblock(File& file, const file_format::Superblock& sb);

}  // namespace mocapdb::internal
