// SingleFileStore: the part every single-file baseline engine shares (Berkeley
// DB without an environment, Tokyo Cabinet, LMDB with MDB_NOSUBDIR): the path
// of the one file holding the data, Files(), and the error for a missing key.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "bench/baselines/fragment_store.h"

namespace mocapdb::bench {

class SingleFileStore : public FragmentStore {
 public:
  std::vector<std::string> Files() const override { return {path_}; }

 protected:
  explicit SingleFileStore(std::string path) : path_(std::move(path)) {}

  const std::string& path() const { return path_; }
  // NotFound "<path>: no key '<key>'", what GetInto returns for a missing key.
  Status MissingKey(std::string_view key) const;

 private:
  std::string path_;
};

}  // namespace mocapdb::bench
