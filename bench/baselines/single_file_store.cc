#include "bench/baselines/single_file_store.h"

namespace mocapdb::bench {

Status SingleFileStore::MissingKey(std::string_view key) const {
  return Status::NotFound(path_ + ": no key '" + std::string(key) + "'");
}

}  // namespace mocapdb::bench
