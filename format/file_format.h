// The mocapdb database file (spec/format.md): versions, constants and the
// on-disk structures. Every struct is a plain, fixed-width, little-endian
// image of its bytes in the file; offsets are u64 file offsets, never
// pointers. Nothing here validates: engine/ checks every field before use
// (spec section 6.3, 11).
//
// Include this header; it includes one header per structure:
//   file_format_superblock.h  TableRef, Superblock          (spec 3.1)
//   file_format_directory.h   DirectorySlot                 (spec 3.2)
//   file_format_entry.h       MotionEntry, ColumnDesc, FragmentDesc (spec 3.3-3.7)
//   file_format_tables.h      SkeletonDesc, SectionDesc     (spec 3.9, 3.10)
//   file_format_lossy.h       LossyRecord, lossy fragments  (spec 3.4.2, 5.3)
#pragma once

#include <array>
#include <bit>
#include <cstdint>

namespace mocapdb::file_format {

static_assert(std::endian::native == std::endian::little,
              "mocapdb maps its little-endian structures in place");

// Every format version ever written (spec section 10). Values are never reused
// or renumbered; add new versions at the end and move kLatest.
enum class FormatVersion : uint32_t {
  kV1 = 1,  // spec/format.md as first released
  kV2 = 2,  // entries may checksum their chunks per stripe (kFlagChecksumStripes)
  kV3 = 3,  // entries may keep the BVH reader's warnings after the key (kFlagWarnings)
  kV4 = 4,  // entries may be lossy (kCompressionLossy) with their record (kFlagLossy)
};
inline constexpr FormatVersion kFirstSupported = FormatVersion::kV1;
inline constexpr FormatVersion kLatest = FormatVersion::kV4;

// "MOCAPDB" and 0x1A (stops `type` on old systems, catches text-mode damage).
inline constexpr std::array<uint8_t, 8> kMagic = {0x4D, 0x4F, 0x43, 0x41, 0x50, 0x44, 0x42, 0x1A};

inline constexpr uint64_t kSuperblockSlotSize = 4096;
inline constexpr uint64_t kSuperblockSlots = 2;
inline constexpr uint64_t kDataStart = kSuperblockSlots * kSuperblockSlotSize;  // 8192
inline constexpr uint64_t kAlignment = 64;  // of every structure and column chunk (spec 2)

inline constexpr uint32_t kMaxKeyLength = 4096;
inline constexpr uint32_t kMaxSectionNameLength = 256;
inline constexpr uint64_t kMaxRawFragmentBytes = uint64_t{1} << 30;
inline constexpr uint32_t kMinDirectoryCapacity = 8;

// Entry flags (MotionEntry::flags).
inline constexpr uint8_t kFlagRootTranslated = 1;  // slot 0 is joint 0's position
// Version 2: the chunk checksum table holds one checksum per stripe of
// kChecksumStripeFrames frames of every chunk (uncompressed motions only).
inline constexpr uint8_t kFlagChecksumStripes = 2;
// Version 3: a warnings record follows the key bytes in the header region
// (spec 3.4.1).
inline constexpr uint8_t kFlagWarnings = 4;
// Version 4: the lossy record follows the warnings record (or the key), spec
// 3.4.2; set exactly on lossy entries.
inline constexpr uint8_t kFlagLossy = 8;
inline constexpr uint8_t kKnownEntryFlags =
    kFlagRootTranslated | kFlagChecksumStripes | kFlagWarnings | kFlagLossy;
// What a writer keeps of a motion's warnings (spec 3.4.1).
inline constexpr uint32_t kMaxStoredWarnings = 64;
inline constexpr uint32_t kMaxWarningLength = 1024;
inline constexpr uint32_t kChecksumStripeFrames = 256;

// ColumnDesc::ordinal bit 31: the column is stored once (spec 3.5).
inline constexpr uint32_t kConstantColumnBit = 0x80000000u;

// Compression codes (MotionEntry::compression).
inline constexpr uint8_t kCompressionNone = 0;
inline constexpr uint8_t kCompressionZstdDeltaShuffle = 1;  // spec 5.2
inline constexpr uint8_t kCompressionLossy = 2;             // spec 5.3 (version 4)

inline constexpr uint64_t RoundUp64(uint64_t x) { return (x + 63) & ~uint64_t{63}; }

}  // namespace mocapdb::file_format

#include "format/file_format_directory.h"
#include "format/file_format_entry.h"
#include "format/file_format_lossy.h"
#include "format/file_format_superblock.h"
#include "format/file_format_tables.h"
