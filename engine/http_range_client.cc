#include "engine/http_range_client.h"

#include <curl/curl.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cstring>
#include <thread>

namespace mocapdb::internal {
namespace {

int64_t NowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// curl_global_init is not thread-safe; a function-local static runs it once.
void GlobalInitOnce() {
  static const bool initialized = [] { return curl_global_init(CURL_GLOBAL_DEFAULT) == 0; }();
  static_cast<void>(initialized);
}

std::string_view Trim(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == '\r' || text.back() == '\n' || text.back() == ' ')) {
    text.remove_suffix(1);
  }
  return text;
}

bool ParseNumber(std::string_view text, uint64_t* value) {
  auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), *value);
  return error == std::errc() && end == text.data() + text.size();
}

bool HeaderIs(std::string_view line, std::string_view name, std::string_view* value) {
  if (line.size() <= name.size() || line[name.size()] != ':') return false;
  for (size_t i = 0; i < name.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(line[i])) != name[i]) return false;
  }
  *value = Trim(line.substr(name.size() + 1));
  return true;
}

}  // namespace

std::string HttpValidator::Describe() const {
  if (!etag.empty()) return "ETag " + etag + ", " + std::to_string(length) + " bytes";
  if (!last_modified.empty()) {
    return "Last-Modified " + last_modified + ", " + std::to_string(length) + " bytes";
  }
  return std::to_string(length) + " bytes, no validator";
}

bool IsDatabaseUrl(std::string_view path) {
  return path.starts_with("http://") || path.starts_with("https://");
}

// One transfer's curl handle and what its answer said.
struct HttpRangeClient::Attempt {
  CURL* easy = nullptr;
  RangeTransfer* transfer = nullptr;
  curl_slist* headers = nullptr;
  CURLcode code = CURLE_OK;
  long status = 0;
  std::string etag;
  std::string last_modified;
  bool has_range = false;
  uint64_t range_first = 0;
  uint64_t range_last = 0;
  uint64_t total = 0;
  bool refused_body = false;  // a 200 whole-file answer, cut off

  static size_t OnHeader(char* data, size_t size, size_t count, void* self) {
    Attempt& a = *static_cast<Attempt*>(self);
    std::string_view line(data, size * count);
    std::string_view value;
    if (line.starts_with("HTTP/")) {
      // A new answer (after a redirect or a 100 Continue): forget the last one's headers.
      a.etag.clear();
      a.last_modified.clear();
      a.has_range = false;
    } else if (HeaderIs(line, "etag", &value)) {
      a.etag = value;
    } else if (HeaderIs(line, "last-modified", &value)) {
      a.last_modified = value;
    } else if (HeaderIs(line, "content-range", &value)) {
      // bytes FIRST-LAST/TOTAL
      if (value.starts_with("bytes ")) value.remove_prefix(6);
      const size_t dash = value.find('-');
      const size_t slash = value.find('/');
      a.has_range = dash != std::string_view::npos && slash != std::string_view::npos &&
                    dash < slash && ParseNumber(value.substr(0, dash), &a.range_first) &&
                    ParseNumber(value.substr(dash + 1, slash - dash - 1), &a.range_last) &&
                    ParseNumber(value.substr(slash + 1), &a.total) && a.range_first <= a.range_last;
    }
    return size * count;
  }

  static size_t OnBody(char* data, size_t size, size_t count, void* self) {
    Attempt& a = *static_cast<Attempt*>(self);
    long status = 0;
    curl_easy_getinfo(a.easy, CURLINFO_RESPONSE_CODE, &status);
    // Only a 206 carries the bytes asked; a 200 would stream the whole file.
    if (status != 206) {
      a.refused_body = true;
      return status >= 300 ? size * count : 0;
    }
    const size_t n = size * count;
    std::vector<std::byte>& body = a.transfer->body;
    // Never more than asked: a server sending more is answering something else.
    if (body.size() + n > a.transfer->length) return 0;
    body.insert(body.end(), reinterpret_cast<std::byte*>(data),
                reinterpret_cast<std::byte*>(data) + n);
    return n;
  }
};

HttpRangeClient::HttpRangeClient(std::string url, const RemoteOptions& options,
                                 std::shared_ptr<RemoteCounters> counters)
    : url_(std::move(url)), options_(options), counters_(std::move(counters)) {
  GlobalInitOnce();
  multi_ = curl_multi_init();
  curl_multi_setopt(multi_, CURLMOPT_MAX_HOST_CONNECTIONS, 8L);
}

HttpRangeClient::~HttpRangeClient() {
  for (void* easy : idle_easy_) curl_easy_cleanup(easy);
  curl_multi_cleanup(multi_);
}

std::string HttpRangeClient::Where(const RangeTransfer& t) const {
  if (t.suffix && t.body.empty()) return url_ + ": the last " + std::to_string(t.length) + " bytes";
  return url_ + ": bytes " + std::to_string(t.first) + "-" + std::to_string(t.first + t.length - 1);
}

Status HttpRangeClient::Fetch(std::span<RangeTransfer> transfers) {
  std::lock_guard<std::mutex> lock(mutex_);
  const int64_t deadline = NowMs() + options_.deadline_ms;
  std::vector<RangeTransfer*> pending;
  for (RangeTransfer& t : transfers) {
    if (t.length > 0) pending.push_back(&t);
  }
  counters_->round_trips.fetch_add(1);
  Status last;
  for (uint32_t attempt = 0; !pending.empty(); ++attempt) {
    std::vector<Attempt> attempts;
    Status fatal = RunOnce(pending, attempts, deadline);
    if (!fatal.ok()) return fatal;
    std::vector<RangeTransfer*> again;
    for (Attempt& a : attempts) {
      Status status = Check(*a.transfer, a);
      if (status.ok()) continue;
      if (!status.IsIOError()) return status;  // an answer that retrying cannot change
      last = status;
      again.push_back(a.transfer);
    }
    pending = std::move(again);
    if (pending.empty()) break;
    const int64_t backoff = int64_t{50} << std::min<uint32_t>(attempt, 10);
    if (attempt >= options_.retries || NowMs() + backoff >= deadline) {
      return Status::IOError(std::string(last.message()) + " (gave up after " +
                             std::to_string(attempt + 1) + " attempts)");
    }
    counters_->retries.fetch_add(pending.size());
    std::this_thread::sleep_for(std::chrono::milliseconds(backoff));
  }
  return Status::Ok();
}

Status HttpRangeClient::RunOnce(std::span<RangeTransfer*> pending, std::vector<Attempt>& attempts,
                                int64_t deadline_ms) {
  attempts.resize(pending.size());
  const int64_t remaining = std::max<int64_t>(1, deadline_ms - NowMs());
  for (size_t i = 0; i < pending.size(); ++i) {
    Attempt& a = attempts[i];
    RangeTransfer& t = *pending[i];
    t.body.clear();
    t.body.reserve(t.length);
    if (idle_easy_.empty()) {
      a.easy = curl_easy_init();
    } else {
      a.easy = idle_easy_.back();
      idle_easy_.pop_back();
      curl_easy_reset(a.easy);
    }
    a.transfer = &t;
    std::string range;
    if (!t.suffix) range = std::to_string(t.first);
    range += '-';
    range += std::to_string(t.suffix ? t.length : t.first + t.length - 1);
    if (pinned_ && !validator_.etag.empty()) {
      a.headers = curl_slist_append(a.headers, ("If-Match: " + validator_.etag).c_str());
    } else if (pinned_ && !validator_.last_modified.empty()) {
      a.headers = curl_slist_append(a.headers,
                                    ("If-Unmodified-Since: " + validator_.last_modified).c_str());
    }
    // A CDN or proxy must not transform the bytes (a gzip body has other offsets).
    a.headers = curl_slist_append(a.headers, "Accept-Encoding: identity");
    curl_easy_setopt(a.easy, CURLOPT_URL, url_.c_str());
    curl_easy_setopt(a.easy, CURLOPT_RANGE, range.c_str());
    curl_easy_setopt(a.easy, CURLOPT_HTTPHEADER, a.headers);
    curl_easy_setopt(a.easy, CURLOPT_FOLLOWLOCATION, 1L);
    curl_easy_setopt(a.easy, CURLOPT_MAXREDIRS, 5L);
    curl_easy_setopt(a.easy, CURLOPT_PROTOCOLS_STR, "http,https");
    curl_easy_setopt(a.easy, CURLOPT_REDIR_PROTOCOLS_STR, "http,https");
    curl_easy_setopt(a.easy, CURLOPT_NOSIGNAL, 1L);
    curl_easy_setopt(a.easy, CURLOPT_CONNECTTIMEOUT_MS, long{options_.connect_timeout_ms});
    curl_easy_setopt(a.easy, CURLOPT_TIMEOUT_MS, static_cast<long>(remaining));
    curl_easy_setopt(a.easy, CURLOPT_HEADERFUNCTION, &Attempt::OnHeader);
    curl_easy_setopt(a.easy, CURLOPT_HEADERDATA, &a);
    curl_easy_setopt(a.easy, CURLOPT_WRITEFUNCTION, &Attempt::OnBody);
    curl_easy_setopt(a.easy, CURLOPT_WRITEDATA, &a);
    curl_easy_setopt(a.easy, CURLOPT_PRIVATE, &a);
    curl_multi_add_handle(multi_, a.easy);
  }
  counters_->requests.fetch_add(pending.size());
  int running = 0;
  do {
    CURLMcode mc = curl_multi_perform(multi_, &running);
    if (mc == CURLM_OK && running > 0) mc = curl_multi_poll(multi_, nullptr, 0, 1000, nullptr);
    if (mc != CURLM_OK) {
      for (Attempt& a : attempts) curl_multi_remove_handle(multi_, a.easy);
      return Status::IOError(url_ + ": " + curl_multi_strerror(mc));
    }
  } while (running > 0);
  int left = 0;
  while (CURLMsg* msg = curl_multi_info_read(multi_, &left)) {
    if (msg->msg != CURLMSG_DONE) continue;
    Attempt* a = nullptr;
    curl_easy_getinfo(msg->easy_handle, CURLINFO_PRIVATE, reinterpret_cast<char**>(&a));
    a->code = msg->data.result;
  }
  for (Attempt& a : attempts) {
    curl_easy_getinfo(a.easy, CURLINFO_RESPONSE_CODE, &a.status);
    curl_multi_remove_handle(multi_, a.easy);
    curl_slist_free_all(a.headers);
    a.headers = nullptr;
    idle_easy_.push_back(a.easy);
    counters_->bytes.fetch_add(a.transfer->body.size());
  }
  return Status::Ok();
}

Status HttpRangeClient::Check(RangeTransfer& t, Attempt& a) {
  const std::string where = Where(t);
  if (a.status == 200 || (a.refused_body && a.status < 300 && a.status != 0)) {
    return Status::NotSupported(where + ": the server ignored the Range header (HTTP " +
                                std::to_string(a.status) +
                                " with the whole file); reading by URL needs range requests");
  }
  if (a.status == 412) {
    return Status::Corruption(where + ": the file on the server changed since it was opened (" +
                              validator_.Describe() +
                              " pinned; HTTP 412 Precondition Failed); Refresh opens the new one");
  }
  if (a.status == 404 || a.status == 410) {
    return Status::NotFound(url_ + ": not found on the server (HTTP " + std::to_string(a.status) +
                            ")");
  }
  if (a.status == 416) {
    return Status::Corruption(where + ": outside the file on the server (HTTP 416)");
  }
  if (a.code != CURLE_OK && a.status != 206) {
    return Status::IOError(where + ": " + curl_easy_strerror(a.code));
  }
  if (a.status >= 500) return Status::IOError(where + ": HTTP " + std::to_string(a.status));
  if (a.status != 206) {
    return Status::IOError(where + ": unexpected answer HTTP " + std::to_string(a.status));
  }
  if (!a.has_range) {
    return Status::NotSupported(where + ": a 206 answer without a Content-Range header");
  }
  const HttpValidator answered{a.etag.starts_with("W/") ? std::string() : a.etag, a.last_modified,
                               a.total};
  if (!pinned_) {
    validator_ = answered;
    pinned_ = true;
  } else if (!(answered.etag == validator_.etag && answered.length == validator_.length &&
               (!validator_.etag.empty() || answered.last_modified == validator_.last_modified))) {
    return Status::Corruption(where + ": the file on the server changed since it was opened (" +
                              validator_.Describe() + " pinned, the answer has " +
                              answered.Describe() + "); Refresh opens the new one");
  }
  // A suffix longer than the file, or a range past its end, is answered cut to the file.
  if (t.suffix) {
    t.length = std::min(t.length, a.total);
    t.first = a.total - t.length;
  } else if (t.first < a.total && t.first + t.length > a.total) {
    t.length = a.total - t.first;
  }
  if (a.range_first != t.first || a.range_last != t.first + t.length - 1) {
    return Status::Corruption(where + ": the server answered bytes " +
                              std::to_string(a.range_first) + "-" + std::to_string(a.range_last));
  }
  if (a.code != CURLE_OK || t.body.size() != t.length) {
    return Status::IOError(where + ": short body, " + std::to_string(t.body.size()) + " of " +
                           std::to_string(t.length) + " bytes" +
                           (a.code != CURLE_OK
                                ? std::string(" (") + curl_easy_strerror(a.code) + ")"
                                : std::string()));
  }
  return Status::Ok();
}

}  // namespace mocapdb::internal
