#include "server/raw_file_route.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <charconv>
#include <filesystem>
#include <optional>

namespace mocapdb::server {
namespace {

constexpr std::string_view kPrefix = "/db/";

Response Plain(unsigned status, std::string message) {
  Response response;
  response.status = status;
  response.content_type = "text/plain; charset=utf-8";
  response.body = std::move(message) + "\n";
  return response;
}

std::optional<uint64_t> Number(std::string_view text) {
  uint64_t value = 0;
  auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || text.empty()) return std::nullopt;
  return value;
}

struct ByteSpan {
  uint64_t first = 0;
  uint64_t last = 0;  // inclusive
};

// One range of a Range header against a file of `size` bytes (RFC 9110 14.1.2), or nullopt.
std::optional<ByteSpan> ParseRange(std::string_view range, uint64_t size) {
  if (!range.starts_with("bytes=") || size == 0) return std::nullopt;
  range.remove_prefix(6);
  const size_t dash = range.find('-');
  if (dash == std::string_view::npos || range.find(',') != std::string_view::npos) {
    return std::nullopt;
  }
  if (dash == 0) {  // the last N bytes
    auto n = Number(range.substr(1));
    if (!n || *n == 0) return std::nullopt;
    return ByteSpan{size - std::min(*n, size), size - 1};
  }
  auto first = Number(range.substr(0, dash));
  if (!first || *first >= size) return std::nullopt;
  if (dash + 1 == range.size()) return ByteSpan{*first, size - 1};
  auto last = Number(range.substr(dash + 1));
  if (!last || *last < *first) return std::nullopt;
  return ByteSpan{*first, std::min(*last, size - 1)};
}

}  // namespace

bool IsRawFileTarget(std::string_view target) { return target.starts_with(kPrefix); }

Response RawFileRoute(const Catalog& catalog, std::string_view method, std::string_view target,
                      std::string_view range, std::string_view if_match) {
  if (method != "GET" && method != "HEAD") {
    Response response = Plain(405, "only GET and HEAD are served");
    response.headers.emplace_back("Allow", "GET, HEAD");
    return response;
  }
  const std::string& path = catalog.db().path();
  const std::string name = std::filesystem::path(path).filename().string();
  if (target.substr(kPrefix.size()) != name || path.find("://") != std::string::npos) {
    return Plain(404, "no such file: the served database is /db/" + name);
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  struct stat info {};
  if (fd < 0 || ::fstat(fd, &info) != 0) {
    if (fd >= 0) ::close(fd);
    return Plain(500, path + ": cannot be read");
  }
  const uint64_t size = static_cast<uint64_t>(info.st_size);
  const std::string etag = "\"" + std::to_string(info.st_ino) + "-" + std::to_string(size) + "-" +
                           std::to_string(info.st_mtim.tv_sec) + "." +
                           std::to_string(info.st_mtim.tv_nsec) + "\"";
  Response response;
  response.content_type = "application/octet-stream";
  response.headers.emplace_back("ETag", etag);
  response.headers.emplace_back("Accept-Ranges", "bytes");
  ByteSpan span{0, size == 0 ? 0 : size - 1};
  if (!if_match.empty() && if_match != "*" && if_match != etag) {
    ::close(fd);
    Response refused = Plain(412, "the file changed: its ETag is now " + etag);
    refused.headers = response.headers;
    return refused;
  }
  if (!range.empty()) {
    auto asked = ParseRange(range, size);
    if (!asked || asked->last - asked->first + 1 > kMaxRawRangeBytes) {
      ::close(fd);
      Response refused = Plain(416, "one range inside the file's " + std::to_string(size) +
                                        " bytes, at most " + std::to_string(kMaxRawRangeBytes));
      refused.headers.emplace_back("Content-Range", "bytes */" + std::to_string(size));
      return refused;
    }
    span = *asked;
    response.status = 206;
    response.headers.emplace_back("Content-Range", "bytes " + std::to_string(span.first) + "-" +
                                                       std::to_string(span.last) + "/" +
                                                       std::to_string(size));
  } else if (size > kMaxRawRangeBytes) {
    ::close(fd);
    return Plain(416, "the file is larger than one answer carries; ask for ranges");
  }
  const uint64_t length = size == 0 ? 0 : span.last - span.first + 1;
  response.body.resize(length);
  uint64_t done = 0;
  while (done < length) {
    const ssize_t got = ::pread(fd, response.body.data() + done, length - done,
                                static_cast<off_t>(span.first + done));
    if (got <= 0) break;
    done += static_cast<uint64_t>(got);
  }
  ::close(fd);
  if (done != length) return Plain(500, path + ": the file was cut while it was read");
  return response;
}

}  // namespace mocapdb::server
