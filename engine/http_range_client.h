// HttpRangeClient: HTTP range requests for reading one immutable file by URL
// (spec/remote.md), made with libcurl. Internal to engine/.
//
// A batch of ranges is sent together (in parallel over the client's pooled
// connections) and waited on as one round trip. Every answer is checked
// before its bytes are handed out: 206 with the Content-Range asked, the
// whole body, and the validator (ETag, or Last-Modified with the length)
// pinned at open; a request carries that validator (If-Match or
// If-Unmodified-Since). Connection errors, timeouts, 5xx answers and short
// bodies are retried with exponential backoff until the retries or the
// batch's deadline run out. Every error names the URL and the byte range.
//
// Thread-safe: batches from several threads run one after another.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "mocapdb/database.h"
#include "mocapdb/status.h"

namespace mocapdb::internal {

// What identifies one version of the file on the server.
struct HttpValidator {
  std::string etag;           // strong ETag as sent (with its quotes), or empty
  std::string last_modified;  // the Last-Modified header, or empty
  uint64_t length = 0;        // the file's length (Content-Range's total)

  bool operator==(const HttpValidator&) const = default;
  std::string Describe() const;
};

// One range of a batch. Either [first, first + length) or, with `suffix`, the
// last `length` bytes of the file (then `first` is set from the answer).
struct RangeTransfer {
  uint64_t first = 0;
  uint64_t length = 0;
  bool suffix = false;
  std::vector<std::byte> body;  // the answer's bytes, `length` of them on success
};

// What reading by URL has cost, counted across every client of one Database
// (its opens and Refreshes). Thread-safe.
struct RemoteCounters {
  std::atomic<uint64_t> requests{0};
  std::atomic<uint64_t> bytes{0};
  std::atomic<uint64_t> round_trips{0};
  std::atomic<uint64_t> retries{0};
  RemoteReadStats Read() const {
    return RemoteReadStats{requests.load(), bytes.load(), round_trips.load(), retries.load()};
  }
};

class HttpRangeClient {
 public:
  HttpRangeClient(std::string url, const RemoteOptions& options,
                  std::shared_ptr<RemoteCounters> counters);
  ~HttpRangeClient();
  HttpRangeClient(const HttpRangeClient&) = delete;
  HttpRangeClient& operator=(const HttpRangeClient&) = delete;

  const std::string& url() const { return url_; }
  // The validator answers must carry. Before it is pinned the first batch
  // learns it (every answer of that batch must agree).
  const HttpValidator& validator() const { return validator_; }
  bool pinned() const { return pinned_; }

  // Fetches every transfer, in one round trip when nothing fails. On success
  // each body holds exactly its range. A suffix longer than the file is cut
  // to the file's length.
  Status Fetch(std::span<RangeTransfer> transfers);

 private:
  struct Attempt;
  Status RunOnce(std::span<RangeTransfer*> pending, std::vector<Attempt>& attempts,
                 int64_t deadline_ms);
  Status Check(RangeTransfer& transfer, Attempt& attempt);
  std::string Where(const RangeTransfer& transfer) const;

  std::string url_;
  RemoteOptions options_;
  std::mutex mutex_;  // one batch at a time; guards the curl handles and the validator
  void* multi_ = nullptr;
  std::vector<void*> idle_easy_;
  HttpValidator validator_;
  bool pinned_ = false;
  std::shared_ptr<RemoteCounters> counters_;
};

// Whether `path` names a database by URL (http:// or https://).
bool IsDatabaseUrl(std::string_view path);

}  // namespace mocapdb::internal
