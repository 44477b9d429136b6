#include "engine/superblock.h"

#include <unistd.h>

#include <cstddef>
#include <cstring>

namespace mocapdb::internal {
namespace ff = file_format;
namespace {

bool AllZero(const void* data, size_t length) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < length; ++i) {
    if (p[i] != 0) return false;
  }
  return true;
}

std::string Where(const std::string& path, uint64_t offset) {
  return path + ": offset " + std::to_string(offset) + " (superblock): ";
}

Status CheckTable(const ff::TableRef& table, uint64_t element_size, uint64_t file_end,
                  const char* name, const std::string& where) {
  if (table.count == 0) {
    if (table.length != 0)
      return Status::Corruption(where + name + " table: length without elements");
    return Status::Ok();
  }
  if (table.count > file_end / element_size || table.length != table.count * element_size) {
    return Status::Corruption(where + name + " table: length " + std::to_string(table.length) +
                              " does not hold " + std::to_string(table.count) + " elements");
  }
  if (table.offset % ff::kAlignment != 0 || table.offset < ff::kDataStart ||
      table.offset > file_end || table.length > file_end - table.offset) {
    return Status::Corruption(where + name + " table at " + std::to_string(table.offset) + " (" +
                              std::to_string(table.length) +
                              " bytes) lies outside the committed file (end " +
                              std::to_string(file_end) + ")");
  }
  return Status::Ok();
}

}  // namespace

Status ValidateSuperblock(const ff::Superblock& sb, uint64_t file_size, const std::string& path,
                          uint64_t slot_offset) {
  std::string where = Where(path, slot_offset);
  if (sb.file_end % ff::kAlignment != 0 || sb.file_end < ff::kDataStart) {
    return Status::Corruption(where + "bad committed file end " + std::to_string(sb.file_end));
  }
  if (sb.file_end > file_size) {
    return Status::Corruption(where + "the file is truncated: the committed state ends at " +
                              std::to_string(sb.file_end) + " but the file has " +
                              std::to_string(file_size) + " bytes");
  }
  MOCAPDB_RETURN_IF_ERROR(
      CheckTable(sb.directory, sizeof(ff::DirectorySlot), sb.file_end, "directory", where));
  MOCAPDB_RETURN_IF_ERROR(
      CheckTable(sb.entries, sizeof(ff::MotionEntry), sb.file_end, "entry", where));
  MOCAPDB_RETURN_IF_ERROR(
      CheckTable(sb.skeletons, sizeof(ff::SkeletonDesc), sb.file_end, "skeleton", where));
  MOCAPDB_RETURN_IF_ERROR(
      CheckTable(sb.sections, sizeof(ff::SectionDesc), sb.file_end, "section", where));
  uint64_t capacity = sb.directory.count;
  bool power_of_two = capacity != 0 && (capacity & (capacity - 1)) == 0;
  if (sb.entries.count > 0 &&
      (!power_of_two || capacity < ff::kMinDirectoryCapacity || capacity / 2 < sb.entries.count)) {
    return Status::Corruption(where + "directory capacity " + std::to_string(capacity) +
                              " is not a power of two >= 8 and twice the " +
                              std::to_string(sb.entries.count) + " motions");
  }
  if (sb.entries.count > 0xFFFFFFFEull) {
    return Status::Corruption(where + "too many motions");
  }
  return Status::Ok();
}

namespace {

struct Slot {
  ff::Superblock sb;
  bool written = false;  // not all zero (and present)
  bool valid = false;    // magic, checksum, version and slot right
  Status usable;         // bounds, for a valid slot
  std::string damage;    // why a written slot is not valid
};

// Reads both slots once. Returns false with choice->error set on a read error
// or an unsupported version.
bool ReadSlots(const SuperblockSource& source, uint64_t file_size, Slot* slots,
               SuperblockChoice* choice) {
  for (uint64_t i = 0; i < ff::kSuperblockSlots; ++i) {
    uint64_t offset = i * ff::kSuperblockSlotSize;
    std::string where = Where(source.path, offset);
    Slot& slot = slots[i];
    slot = Slot{};
    ff::Superblock& sb = slot.sb;
    auto got = source.read_up_to(offset, &sb, sizeof(sb));
    if (!got.ok()) {
      choice->error = got.status();
      return false;
    }
    if (*got < sizeof(sb)) {
      slot.written = *got > 0 && !AllZero(&sb, *got);
      slot.damage = where + "missing (the file has " + std::to_string(file_size) + " bytes)";
      continue;
    }
    if (AllZero(&sb, sizeof(sb))) continue;
    slot.written = true;
    if (std::memcmp(sb.magic, ff::kMagic.data(), ff::kMagic.size()) != 0) {
      slot.damage = where + "bad magic: not a mocapdb database";
      continue;
    }
    if (sb.superblock_size != sizeof(ff::Superblock) ||
        Checksum64(&sb, ff::kSuperblockChecksummedBytes, ChecksumSeed::kSuperblock) !=
            sb.checksum) {
      slot.damage = where + "checksum mismatch (the superblock is damaged)";
      continue;
    }
    if (sb.format_version < static_cast<uint32_t>(ff::kFirstSupported) ||
        sb.format_version > static_cast<uint32_t>(ff::kLatest) || sb.incompatible_features != 0) {
      choice->error = Status::NotSupported(
          where + "format version " + std::to_string(sb.format_version) + " (features " +
          std::to_string(sb.incompatible_features) + ") is not supported by this build (versions " +
          std::to_string(static_cast<uint32_t>(ff::kFirstSupported)) + " to " +
          std::to_string(static_cast<uint32_t>(ff::kLatest)) + ")");
      return false;
    }
    if (sb.generation == 0 || SlotOffset(sb.generation) != offset) {
      slot.damage =
          where + "generation " + std::to_string(sb.generation) + " does not belong in this slot";
      continue;
    }
    slot.valid = true;
  }
  return true;
}

// Whether damaged slot `slot` (at `offset`) can only have held a state older
// than `chosen`, or the same state. Its fields are read as they are: one
// flipped bit leaves all but one field intact, and a newer commit has a
// higher generation and (its metadata appended after the older state's) a
// file_end at least as high, equal only when it names the same tables (a
// compaction's twin superblocks). Anything else counts as possibly newer.
bool CertainlyNotNewer(const Slot& slot, uint64_t offset, const ff::Superblock& chosen) {
  if (slot.sb.generation >= chosen.generation || SlotOffset(slot.sb.generation) != offset) {
    return false;
  }
  if (slot.sb.file_end < chosen.file_end) return true;
  const size_t tables = offsetof(ff::Superblock, sections) + sizeof(ff::TableRef) -
                        offsetof(ff::Superblock, directory);
  return slot.sb.file_end == chosen.file_end &&
         std::memcmp(&slot.sb.directory, &chosen.directory, tables) == 0;
}

}  // namespace

SuperblockChoice ChooseSuperblock(const File& file, uint64_t file_size) {
  SuperblockSource source{file.path(),
                          [&file](uint64_t offset, void* buffer, size_t length) {
                            return file.ReadUpTo(offset, buffer, length);
                          },
                          [&file] { return file.Size(); }};
  return ChooseSuperblock(source, file_size);
}

SuperblockChoice ChooseSuperblock(const SuperblockSource& source, uint64_t file_size) {
  SuperblockChoice choice;
  Slot slots[ff::kSuperblockSlots];
  // A reader may read a slot while the writer's 4096-byte pwrite of it is
  // being copied into the page cache; such a slot reads as damaged for a
  // moment. Damage that stays over a few reads is damage.
  constexpr int kReads = 3;
  for (int read = 0; read < kReads; ++read) {
    if (!ReadSlots(source, file_size, slots, &choice)) return choice;
    bool damaged = false;
    for (const Slot& slot : slots) damaged |= slot.written && !slot.valid;
    if (!damaged) break;
    if (read + 1 < kReads) ::usleep(2000);
  }
  // The caller's size may predate these reads: a writer committing in between
  // makes a sound superblock look truncated. Every state a slot read here can
  // name was written before that slot, so the size taken now covers it.
  if (auto now = source.size(); now.ok() && *now > file_size) file_size = *now;
  for (uint64_t i = 0; i < ff::kSuperblockSlots; ++i) {
    if (!slots[i].valid) continue;
    slots[i].usable =
        ValidateSuperblock(slots[i].sb, file_size, source.path, i * ff::kSuperblockSlotSize);
  }
  const Slot* best = nullptr;
  for (const Slot& slot : slots) {
    if (slot.valid && slot.usable.ok() &&
        (best == nullptr || slot.sb.generation > best->sb.generation)) {
      best = &slot;
    }
  }
  if (best == nullptr) {
    std::string message;
    for (uint64_t i = 0; i < ff::kSuperblockSlots; ++i) {
      const Slot& slot = slots[i];
      std::string reason = slot.valid ? std::string(slot.usable.message())
                           : slot.written
                               ? slot.damage
                               : Where(source.path, i * ff::kSuperblockSlotSize) +
                                     (slot.damage.empty() ? "never written" : slot.damage);
      if (!message.empty()) message += "; ";
      message += reason;
    }
    choice.error = Status::Corruption("no usable superblock: " + message);
    return choice;
  }
  const uint64_t generation = best->sb.generation;
  for (uint64_t i = 0; i < ff::kSuperblockSlots; ++i) {
    const Slot& slot = slots[i];
    if (&slot == best || !slot.written || (slot.valid && slot.usable.ok())) continue;
    const uint64_t offset = i * ff::kSuperblockSlotSize;
    if (slot.valid) {
      // Sound, but its state does not fit the file (truncated, bad tables).
      choice.rejections.push_back(std::string(slot.usable.message()));
      if (slot.sb.generation > generation) {
        choice.newer_state_rejected = true;
        choice.rejections.back() +=
            ": the commit of generation " + std::to_string(slot.sb.generation) +
            " is unreadable (the state read is generation " + std::to_string(generation) + ")";
      }
      continue;
    }
    if (CertainlyNotNewer(slot, offset, best->sb)) {
      choice.rejections.push_back(slot.damage + ": it held generation " +
                                  std::to_string(slot.sb.generation) +
                                  ", not newer than the intact generation " +
                                  std::to_string(generation) + " read; nothing is lost");
      continue;
    }
    choice.newer_state_rejected = true;
    const std::string lost = slot.sb.generation == generation + 1
                                 ? "generation " + std::to_string(generation + 1)
                                 : "a generation after " + std::to_string(generation);
    choice.rejections.push_back(slot.damage + ": the commit of " + lost +
                                " is lost (the state read is generation " +
                                std::to_string(generation) + ")");
  }
  choice.chosen = best->sb;
  return choice;
}

void SealSuperblock(ff::Superblock* sb) {
  std::memcpy(sb->magic, ff::kMagic.data(), ff::kMagic.size());
  sb->format_version = static_cast<uint32_t>(ff::kLatest);
  sb->superblock_size = sizeof(ff::Superblock);
  sb->checksum = Checksum64(sb, ff::kSuperblockChecksummedBytes, ChecksumSeed::kSuperblock);
}

Status WriteSuperblock(File& file, const ff::Superblock& sb) {
  unsigned char page[ff::kSuperblockSlotSize] = {};
  std::memcpy(page, &sb, sizeof(sb));
  return file.WriteAll(SlotOffset(sb.generation), page, sizeof(page));
}

}  // namespace mocapdb::internal
