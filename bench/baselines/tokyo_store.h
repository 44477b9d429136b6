// TokyoStore: a Tokyo Cabinet hash database (the paper's second engine) as a
// FragmentStore.
//
// Reads map the first xmsiz bytes of the file; Reopen() raises xmsiz to the
// file size so every read is served from the map. tchdbget3 silently
// truncates to the buffer it is given, so a value that exactly fills the
// buffer is checked with tchdbvsiz. The handle is always closed with
// tchdbclose (a writer that is not closed leaves a damaged file).
#pragma once

#include <tchdb.h>
#include <tcutil.h>

#include <memory>
#include <string>

#include "bench/baselines/single_file_store.h"

namespace mocapdb::bench {

struct TokyoOptions {
  uint64_t expected_records = 0;  // sizes the bucket array (2x this); 0 = TC's default
};

class TokyoStore : public SingleFileStore {
 public:
  // Creates (truncating) the database file at `path`.
  static Result<std::unique_ptr<TokyoStore>> Create(const std::string& path,
                                                    const TokyoOptions& options);
  ~TokyoStore() override;

  Status Put(std::string_view key, std::span<const std::byte> value) override;
  Status Sync() override;
  Status Reopen() override;
  Result<size_t> GetInto(std::string_view key, std::span<std::byte> out) override;
  // Keeps one spare byte in *scratch so a fit is told apart from a truncation.
  Result<std::span<const std::byte>> Fetch(std::string_view key,
                                           std::vector<std::byte>* scratch) override;
  StoreSettings Settings() const override;

 private:
  TokyoStore(std::string path, const TokyoOptions& options)
      : SingleFileStore(std::move(path)), options_(options) {}
  Status Open(bool create);
  void Close();
  Status Error(std::string_view what) const;

  TokyoOptions options_;
  TCHDB* hdb_ = nullptr;
  int64_t xmsiz_ = 0;
};

}  // namespace mocapdb::bench
