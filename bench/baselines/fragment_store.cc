#include "bench/baselines/fragment_store.h"

#include <filesystem>

namespace mocapdb::bench {

Result<std::span<const std::byte>> FragmentStore::Fetch(std::string_view key,
                                                        std::vector<std::byte>* scratch) {
  MOCAPDB_ASSIGN_OR_RETURN(size_t size, GetInto(key, *scratch));
  if (size > scratch->size()) {
    scratch->resize(size);
    MOCAPDB_ASSIGN_OR_RETURN(size, GetInto(key, *scratch));
    if (size > scratch->size()) {
      return Status::IOError("value under '" + std::string(key) + "' grew while being read");
    }
  }
  return std::span<const std::byte>(scratch->data(), size);
}

uint64_t FileBytes(const std::vector<std::string>& files) {
  uint64_t total = 0;
  for (const std::string& file : files) {
    std::error_code error;
    uintmax_t size = std::filesystem::file_size(file, error);
    if (!error) total += size;
  }
  return total;
}

}  // namespace mocapdb::bench
