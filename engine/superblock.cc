#include "engine/superblock.h"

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
    if (table.length != 0) return Status::Corruption(where + name + " table: length without elements");
    return Status::Ok();
  }
  if (table.count > file_end / element_size || table.length != table.count * element_size) {
    return Status::Corruption(where + name + " table: length " + std::to_string(table.length) +
                              " does not hold " + std::to_string(table.count) + " elements");
  }
  if (table.offset % ff::kAlignment != 0 || table.offset < ff::kDataStart ||
      table.offset > file_end || table.length > file_end - table.offset) {
    return Status::Corruption(where + name + " table at " + std::to_string(table.offset) +
                              " (" + std::to_string(table.length) +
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

SuperblockChoice ChooseSuperblock(const File& file, uint64_t file_size) {
  struct Slot {
    ff::Superblock sb;
    bool valid = false;      // checksum and version right
    Status usable;           // bounds
  };
  SuperblockChoice choice;
  Slot slots[ff::kSuperblockSlots];
  std::vector<std::string> problems;
  std::vector<std::string> unwritten;
  for (uint64_t i = 0; i < ff::kSuperblockSlots; ++i) {
    uint64_t offset = i * ff::kSuperblockSlotSize;
    std::string where = Where(file.path(), offset);
    ff::Superblock& sb = slots[i].sb;
    auto got = file.ReadUpTo(offset, &sb, sizeof(sb));
    if (!got.ok()) {
      choice.error = got.status();
      return choice;
    }
    if (*got < sizeof(sb)) {
      problems.push_back(where + "missing (the file has " + std::to_string(file_size) + " bytes)");
      continue;
    }
    if (AllZero(&sb, sizeof(sb))) {
      unwritten.push_back(where + "never written");
      continue;
    }
    if (std::memcmp(sb.magic, ff::kMagic.data(), ff::kMagic.size()) != 0) {
      problems.push_back(where + "bad magic: not a mocapdb database");
      continue;
    }
    if (sb.superblock_size != sizeof(ff::Superblock) ||
        Checksum64(&sb, ff::kSuperblockChecksummedBytes, ChecksumSeed::kSuperblock) !=
            sb.checksum) {
      problems.push_back(where + "checksum mismatch (damaged or torn write)");
      continue;
    }
    if (sb.format_version < static_cast<uint32_t>(ff::kFirstSupported) ||
        sb.format_version > static_cast<uint32_t>(ff::kLatest) || sb.incompatible_features != 0) {
      choice.error = Status::NotSupported(
          where + "format version " + std::to_string(sb.format_version) + " (features " +
          std::to_string(sb.incompatible_features) + ") is not supported by this build (versions " +
          std::to_string(static_cast<uint32_t>(ff::kFirstSupported)) + " to " +
          std::to_string(static_cast<uint32_t>(ff::kLatest)) + ")");
      return choice;
    }
    if (sb.generation == 0 || SlotOffset(sb.generation) != offset) {
      problems.push_back(where + "generation " + std::to_string(sb.generation) +
                         " does not belong in this slot");
      continue;
    }
    slots[i].valid = true;
  }
  // The caller's size may predate these reads: a writer committing in between
  // makes a sound superblock look truncated. Every state a slot read here can
  // name was written before that slot, so the size taken now covers it.
  if (auto now = file.Size(); now.ok() && *now > file_size) file_size = *now;
  for (uint64_t i = 0; i < ff::kSuperblockSlots; ++i) {
    if (!slots[i].valid) continue;
    slots[i].usable =
        ValidateSuperblock(slots[i].sb, file_size, file.path(), i * ff::kSuperblockSlotSize);
  }
  const Slot* best = nullptr;
  for (const Slot& slot : slots) {
    if (slot.valid && slot.usable.ok() && (best == nullptr || slot.sb.generation > best->sb.generation)) {
      best = &slot;
    }
  }
  for (const Slot& slot : slots) {
    if (!slot.valid || slot.usable.ok()) continue;
    problems.push_back(std::string(slot.usable.message()));
    if (best == nullptr || slot.sb.generation > best->sb.generation) {
      choice.newer_state_rejected = true;
    }
  }
  choice.rejections = problems;
  if (best == nullptr) {
    std::string message;
    problems.insert(problems.end(), unwritten.begin(), unwritten.end());
    for (const std::string& problem : problems) {
      if (!message.empty()) message += "; ";
      message += problem;
    }
    choice.error = Status::Corruption("no usable superblock: " + message);
    return choice;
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
