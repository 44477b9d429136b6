#include "engine/remote_file.h"

#include <fcntl.h>
#include <linux/userfaultfd.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace mocapdb::internal {
namespace {

constexpr uint64_t kPageBytes = 4096;

// A userfaultfd that handles faults from the kernel too (a write(2) straight
// from the region), where allowed; else one for user-mode faults only, which
// any user may create (vm.unprivileged_userfaultfd = 0 allows it).
int OpenUserfaultfd() {
  int fd = static_cast<int>(::syscall(SYS_userfaultfd, O_CLOEXEC | O_NONBLOCK));
  if (fd < 0 && errno == EPERM) {
    fd = static_cast<int>(::syscall(SYS_userfaultfd, O_CLOEXEC | O_NONBLOCK | UFFD_USER_MODE_ONLY));
  }
  return fd;
}

}  // namespace

RemoteFile::RemoteFile(std::string url, const RemoteOptions& options,
                       std::shared_ptr<RemoteCounters> counters)
    : client_(std::move(url), options, std::move(counters)), options_(options) {}

RemoteFile::~RemoteFile() {
  if (fault_thread_.joinable()) {
    const uint64_t one = 1;
    static_cast<void>(::write(stop_fd_, &one, sizeof(one)));
    fault_thread_.join();
  }
  if (stop_fd_ >= 0) ::close(stop_fd_);
  if (uffd_ >= 0) ::close(uffd_);
  if (region_ != nullptr) ::munmap(region_, region_bytes_);
}

Result<std::shared_ptr<RemoteFile>> RemoteFile::Open(const std::string& url,
                                                     const RemoteOptions& options,
                                                     std::shared_ptr<RemoteCounters> counters) {
  std::shared_ptr<RemoteFile> file(new RemoteFile(url, options, std::move(counters)));
  RangeTransfer opening[2];
  opening[0].first = 0;
  opening[0].length = kOpenHeadBytes;
  opening[1].suffix = true;
  opening[1].length = kOpenTailBytes;
  MOCAPDB_RETURN_IF_ERROR(file->client_.Fetch(opening));
  if (file->length() == 0) {
    return Status::Corruption(url + ": the file is empty (not a mocapdb database)");
  }
  MOCAPDB_RETURN_IF_ERROR(file->MapRegion());
  std::lock_guard<std::mutex> lock(file->mutex_);
  const uint64_t length = file->length();
  for (const RangeTransfer& part : opening) {
    // Whole blocks only (the last block of the file is whole at its end).
    uint64_t block = (part.first + kBlockBytes - 1) / kBlockBytes;
    for (; block * kBlockBytes < part.first + part.length; ++block) {
      const uint64_t begin = block * kBlockBytes;
      const uint64_t end = std::min(begin + kBlockBytes, length);
      if (end > part.first + part.length) break;
      if (file->blocks_[block] == BlockState::kPresent) continue;
      file->Install(block,
                    std::span<const std::byte>(part.body).subspan(begin - part.first, end - begin));
    }
  }
  return file;
}

Status RemoteFile::MapRegion() {
  region_bytes_ = (length() + kBlockBytes - 1) / kBlockBytes * kBlockBytes;
  void* address =
      ::mmap(nullptr, region_bytes_, PROT_READ, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  if (address == MAP_FAILED) {
    return Status::IOError(url() + ": reserving " + std::to_string(region_bytes_) +
                           " bytes: " + std::strerror(errno));
  }
  region_ = static_cast<std::byte*>(address);
  // A forked child gets no copy: its region would not be registered and would
  // read zeros where blocks are absent. A child opens its own handle.
  ::madvise(region_, region_bytes_, MADV_DONTFORK);
  blocks_.assign(region_bytes_ / kBlockBytes, BlockState::kAbsent);
  uffd_ = OpenUserfaultfd();
  if (uffd_ < 0) {
    return Status::NotSupported(url() +
                                ": reading by URL needs userfaultfd(2): " + std::strerror(errno));
  }
  uffdio_api api{};
  api.api = UFFD_API;
  uffdio_register reg{};
  reg.range.start = reinterpret_cast<uint64_t>(region_);
  reg.range.len = region_bytes_;
  reg.mode = UFFDIO_REGISTER_MODE_MISSING;
  if (::ioctl(uffd_, UFFDIO_API, &api) != 0 || ::ioctl(uffd_, UFFDIO_REGISTER, &reg) != 0) {
    return Status::NotSupported(
        url() + ": registering the region with userfaultfd: " + std::strerror(errno));
  }
  stop_fd_ = ::eventfd(0, EFD_CLOEXEC);
  if (stop_fd_ < 0) return Status::IOError(url() + ": eventfd: " + std::strerror(errno));
  fault_thread_ = std::thread([this] { HandleFaults(); });
  return Status::Ok();
}

Status RemoteFile::Fetch(std::span<const Range> ranges) {
  std::vector<uint64_t> wanted;
  for (const Range& range : ranges) {
    if (range.length == 0) continue;
    if (range.offset > length() || range.length > length() - range.offset) {
      return Status::Corruption(url() + ": bytes " + std::to_string(range.offset) + "-" +
                                std::to_string(range.offset + range.length - 1) +
                                " lie past the end of the file (" + std::to_string(length()) +
                                " bytes)");
    }
    const uint64_t last = (range.offset + range.length - 1) / kBlockBytes;
    for (uint64_t block = range.offset / kBlockBytes; block <= last; ++block) {
      wanted.push_back(block);
    }
  }
  std::sort(wanted.begin(), wanted.end());
  wanted.erase(std::unique(wanted.begin(), wanted.end()), wanted.end());
  return FetchBlocks(wanted);
}

Status RemoteFile::FetchBlocks(const std::vector<uint64_t>& blocks) {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    std::vector<uint64_t> mine;
    for (uint64_t block : blocks) {
      if (blocks_[block] != BlockState::kAbsent) continue;
      blocks_[block] = BlockState::kFetching;
      mine.push_back(block);
    }
    if (!mine.empty()) {
      lock.unlock();
      // Runs of adjacent blocks, one request each, all in one batch.
      std::vector<RangeTransfer> transfers;
      for (size_t i = 0; i < mine.size();) {
        size_t j = i + 1;
        while (j < mine.size() && mine[j] == mine[j - 1] + 1) ++j;
        RangeTransfer& t = transfers.emplace_back();
        t.first = mine[i] * kBlockBytes;
        t.length = std::min((mine[j - 1] + 1) * kBlockBytes, length()) - t.first;
        i = j;
      }
      Status status = client_.Fetch(transfers);
      lock.lock();
      if (!status.ok()) {
        for (uint64_t block : mine) blocks_[block] = BlockState::kAbsent;
        fetched_.notify_all();
        return status;
      }
      for (const RangeTransfer& t : transfers) {
        for (uint64_t at = 0; at < t.length; at += kBlockBytes) {
          Install((t.first + at) / kBlockBytes, std::span<const std::byte>(t.body).subspan(
                                                    at, std::min(kBlockBytes, t.length - at)));
        }
      }
      EvictOverBudget(blocks);
      fetched_.notify_all();
    }
    // Blocks another thread was fetching: wait for them; if its fetch failed, try ours.
    bool absent = false;
    for (uint64_t block : blocks) {
      fetched_.wait(lock, [&] { return blocks_[block] != BlockState::kFetching; });
      absent |= blocks_[block] == BlockState::kAbsent;
    }
    if (!absent) return Status::Ok();
  }
}

void RemoteFile::Install(uint64_t block, std::span<const std::byte> bytes) {
  std::vector<std::byte> padded;
  const std::byte* source = bytes.data();
  if (bytes.size() != kBlockBytes) {
    padded.assign(kBlockBytes, std::byte{0});
    std::memcpy(padded.data(), bytes.data(), bytes.size());
    source = padded.data();
  }
  // Page by page where a page is already there (a fault's wake raced an
  // install): UFFDIO_COPY refuses a range holding a present page.
  for (uint64_t done = 0; done < kBlockBytes;) {
    uffdio_copy copy{};
    copy.dst = reinterpret_cast<uint64_t>(region_ + block * kBlockBytes + done);
    copy.src = reinterpret_cast<uint64_t>(source + done);
    copy.len = kBlockBytes - done;
    if (::ioctl(uffd_, UFFDIO_COPY, &copy) == 0) break;
    if (errno == EAGAIN && copy.copy <= 0) continue;  // the mapping was changing: again
    if (copy.copy > 0) {
      done += static_cast<uint64_t>(copy.copy);
    } else {
      done += kPageBytes;  // EEXIST: that page is present
    }
  }
  blocks_[block] = BlockState::kPresent;
  fetch_order_.push_back(block);
  ++present_blocks_;
}

void RemoteFile::EvictOverBudget(const std::vector<uint64_t>& keep) {
  const uint64_t budget = std::max<uint64_t>(1, options_.cache_bytes / kBlockBytes);
  for (size_t looked = fetch_order_.size(); present_blocks_ > budget && looked > 0; --looked) {
    const uint64_t block = fetch_order_.front();
    fetch_order_.pop_front();
    if (std::binary_search(keep.begin(), keep.end(), block)) {
      fetch_order_.push_back(block);
      continue;
    }
    // A pointer into the block stays valid: a later touch faults and fetches it again.
    blocks_[block] = BlockState::kAbsent;
    ::madvise(region_ + block * kBlockBytes, kBlockBytes, MADV_DONTNEED);
    --present_blocks_;
  }
}

void RemoteFile::HandleFaults() {
  pollfd fds[2] = {{uffd_, POLLIN, 0}, {stop_fd_, POLLIN, 0}};
  for (;;) {
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      return;
    }
    if (fds[1].revents != 0) return;
    uffd_msg msg;
    const ssize_t got = ::read(uffd_, &msg, sizeof(msg));
    if (got != static_cast<ssize_t>(sizeof(msg)) || msg.event != UFFD_EVENT_PAGEFAULT) continue;
    const uint64_t offset = msg.arg.pagefault.address - reinterpret_cast<uint64_t>(region_);
    const uint64_t block = offset / kBlockBytes;
    Status status = FetchBlocks({block});
    if (!status.ok()) {
      // The touching thread is inside a read that did not fetch first; it
      // cannot be given an error, and must not be given other bytes.
      std::fprintf(stderr, "mocapdb: %s (a read of a database by URL could not go on)\n",
                   std::string(status.message()).c_str());
      std::_Exit(1);
    }
    // The block may have been installed before this fault was read: wake its page.
    uffdio_range range{reinterpret_cast<uint64_t>(region_) + offset / kPageBytes * kPageBytes,
                       kPageBytes};
    ::ioctl(uffd_, UFFDIO_WAKE, &range);
  }
}

}  // namespace mocapdb::internal
