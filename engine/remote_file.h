// RemoteFile: a database file read by URL, seen as one read-only region of
// memory of the file's length (spec/remote.md). Internal to engine/.
//
// The region is anonymous memory registered with userfaultfd: its 16 KiB
// blocks are absent until fetched. Reads that know their byte ranges first
// (open, Find, Get, a section, a skeleton) call Fetch, which fetches every
// absent block of those ranges in one batch of range requests (adjacent
// blocks in one request) and returns any error as a Status naming the URL
// and the bytes. Any other touch of an absent block faults; a handler thread
// fetches that block and the touch goes on. A fetch that fails there has no
// caller to return to: the process stops with the error on stderr (the
// planned reads above fetch first so that this does not happen to them).
//
// The cache is bounded (RemoteOptions::cache_bytes): past it the blocks
// fetched longest ago are dropped (MADV_DONTNEED). A pointer into a dropped
// block stays valid: touching it again fetches it again, of the same version
// of the file (the validator is pinned), or fails as above. So views over a
// URL are as valid as over a local file, at the price of a fetch.
//
// Thread-safe. The region lives until the RemoteFile is destroyed.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "engine/http_range_client.h"
#include "mocapdb/database.h"
#include "mocapdb/status.h"

namespace mocapdb::internal {

class RemoteFile {
 public:
  // Small enough that a lookup's three structures (slot, entry, key) cost a
  // few KiB each, large enough that a whole motion is a few requests' worth of
  // blocks, which adjacent misses coalesce into one request anyway.
  static constexpr uint64_t kBlockBytes = uint64_t{16} << 10;
  // What an open fetches in its one round trip: the head (both superblock
  // slots) and the tail, where every commit writes its metadata (directory,
  // entries, skeleton and section tables; spec/format.md 2).
  static constexpr uint64_t kOpenHeadBytes = kBlockBytes;
  static constexpr uint64_t kOpenTailBytes = uint64_t{256} << 10;

  // Opens `url`: one round trip (the head and the tail in parallel), which
  // pins the file's validator and length. Its requests count in `counters`.
  static Result<std::shared_ptr<RemoteFile>> Open(const std::string& url,
                                                  const RemoteOptions& options,
                                                  std::shared_ptr<RemoteCounters> counters);
  ~RemoteFile();
  RemoteFile(const RemoteFile&) = delete;
  RemoteFile& operator=(const RemoteFile&) = delete;

  const std::string& url() const { return client_.url(); }
  const std::byte* data() const { return region_; }
  uint64_t length() const { return client_.validator().length; }
  const HttpValidator& validator() const { return client_.validator(); }

  // Makes bytes [offset, offset + length) of every range present, fetching
  // the absent blocks in one batch. Ranges past the file's end are
  // Corruption (a damaged or hostile offset).
  struct Range {
    uint64_t offset = 0;
    uint64_t length = 0;
  };
  Status Fetch(std::span<const Range> ranges);
  Status Fetch(uint64_t offset, uint64_t length) {
    const Range range{offset, length};
    return Fetch(std::span<const Range>(&range, 1));
  }

 private:
  RemoteFile(std::string url, const RemoteOptions& options,
             std::shared_ptr<RemoteCounters> counters);
  Status MapRegion();
  // Fetches the absent blocks among `blocks` (sorted, unique) and installs them.
  Status FetchBlocks(const std::vector<uint64_t>& blocks);
  // Copies `bytes` (of block `block`, short only for the last one) into the region.
  void Install(uint64_t block, std::span<const std::byte> bytes);
  void EvictOverBudget(const std::vector<uint64_t>& keep);
  void HandleFaults();

  enum class BlockState : uint8_t { kAbsent, kFetching, kPresent };

  HttpRangeClient client_;
  RemoteOptions options_;
  std::byte* region_ = nullptr;
  uint64_t region_bytes_ = 0;
  int uffd_ = -1;
  int stop_fd_ = -1;
  std::thread fault_thread_;

  std::mutex mutex_;
  std::condition_variable fetched_;
  std::vector<BlockState> blocks_;
  std::deque<uint64_t> fetch_order_;  // present blocks, oldest fetch first
  uint64_t present_blocks_ = 0;
};

}  // namespace mocapdb::internal
