// Boost.Interprocess against the system calls engine/ uses (issue 11: a named
// library is used where it serves as well as today's code). Warm page cache,
// one thread, a 64 MB file:
//   BM_MapTouchUnmap/mmap           mmap(2) of the file, one byte read per page, munmap
//   BM_MapTouchUnmap/interprocess   the same through file_mapping + mapped_region
//   BM_MapBeyondEnd/<how>           a mapping twice the file's size (how engine/ lets a
//                                   file grow under its readers without a remap)
//   BM_WriterLock/flock             flock(LOCK_EX|LOCK_NB) + unlock on an open file
//   BM_WriterLock/interprocess      file_lock::try_lock + unlock
// Before timing, the program prints whether a second lock on the same file from
// the same process is refused: flock refuses it (two open file descriptions),
// Boost's file_lock (POSIX fcntl record locks, owned per process) grants it, so
// it cannot keep "a second writer gets Busy" inside one process.
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <unistd.h>

#include <boost/interprocess/file_mapping.hpp>
#include <boost/interprocess/mapped_region.hpp>
#include <boost/interprocess/sync/file_lock.hpp>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace {

namespace bip = boost::interprocess;

constexpr size_t kFileBytes = size_t{64} << 20;
constexpr size_t kPage = 4096;

const std::string& TestFile() {
  static const std::string path = [] {
    std::string file = (std::filesystem::temp_directory_path() / "mocapdb_mapping_bench.bin");
    std::vector<char> bytes(kFileBytes, 7);
    std::FILE* out = std::fopen(file.c_str(), "wb");
    std::fwrite(bytes.data(), 1, bytes.size(), out);
    std::fclose(out);
    return file;
  }();
  return path;
}

uint64_t TouchPages(const volatile char* data, size_t length) {
  uint64_t sum = 0;
  for (size_t i = 0; i < length; i += kPage) sum += static_cast<unsigned char>(data[i]);
  return sum;
}

void BM_MapTouchUnmap_Mmap(benchmark::State& state) {
  const int fd = ::open(TestFile().c_str(), O_RDONLY);
  for (auto _ : state) {
    void* map = ::mmap(nullptr, kFileBytes, PROT_READ, MAP_SHARED, fd, 0);
    benchmark::DoNotOptimize(TouchPages(static_cast<const char*>(map), kFileBytes));
    ::munmap(map, kFileBytes);
  }
  ::close(fd);
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(kFileBytes));
}
BENCHMARK(BM_MapTouchUnmap_Mmap)->Name("BM_MapTouchUnmap/mmap")->Unit(benchmark::kMicrosecond);

void BM_MapTouchUnmap_Interprocess(benchmark::State& state) {
  bip::file_mapping file(TestFile().c_str(), bip::read_only);
  for (auto _ : state) {
    bip::mapped_region region(file, bip::read_only, 0, kFileBytes);
    benchmark::DoNotOptimize(
        TouchPages(static_cast<const char*>(region.get_address()), region.get_size()));
  }
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(kFileBytes));
}
BENCHMARK(BM_MapTouchUnmap_Interprocess)
    ->Name("BM_MapTouchUnmap/interprocess")
    ->Unit(benchmark::kMicrosecond);

void BM_MapBeyondEnd_Mmap(benchmark::State& state) {
  const int fd = ::open(TestFile().c_str(), O_RDONLY);
  for (auto _ : state) {
    void* map = ::mmap(nullptr, 2 * kFileBytes, PROT_READ, MAP_SHARED, fd, 0);
    if (map == MAP_FAILED) state.SkipWithError("mmap beyond the end failed");
    ::munmap(map, 2 * kFileBytes);
  }
  ::close(fd);
}
BENCHMARK(BM_MapBeyondEnd_Mmap)->Name("BM_MapBeyondEnd/mmap");

void BM_MapBeyondEnd_Interprocess(benchmark::State& state) {
  bip::file_mapping file(TestFile().c_str(), bip::read_only);
  for (auto _ : state) {
    try {
      bip::mapped_region region(file, bip::read_only, 0, 2 * kFileBytes);
      benchmark::DoNotOptimize(region.get_address());
    } catch (const bip::interprocess_exception& e) {
      state.SkipWithError(e.what());
      break;
    }
  }
}
BENCHMARK(BM_MapBeyondEnd_Interprocess)->Name("BM_MapBeyondEnd/interprocess");

void BM_WriterLock_Flock(benchmark::State& state) {
  const int fd = ::open(TestFile().c_str(), O_RDONLY);
  for (auto _ : state) {
    benchmark::DoNotOptimize(::flock(fd, LOCK_EX | LOCK_NB));
    ::flock(fd, LOCK_UN);
  }
  ::close(fd);
}
BENCHMARK(BM_WriterLock_Flock)->Name("BM_WriterLock/flock");

void BM_WriterLock_Interprocess(benchmark::State& state) {
  bip::file_lock lock(TestFile().c_str());
  for (auto _ : state) {
    benchmark::DoNotOptimize(lock.try_lock());
    lock.unlock();
  }
}
BENCHMARK(BM_WriterLock_Interprocess)->Name("BM_WriterLock/interprocess");

void PrintLockSemantics() {
  const int first = ::open(TestFile().c_str(), O_RDONLY);
  const int second = ::open(TestFile().c_str(), O_RDONLY);
  const bool flock_first = ::flock(first, LOCK_EX | LOCK_NB) == 0;
  const bool flock_second = ::flock(second, LOCK_EX | LOCK_NB) == 0;
  ::close(first);
  ::close(second);
  bip::file_lock lock_a(TestFile().c_str());
  bip::file_lock lock_b(TestFile().c_str());
  const bool boost_first = lock_a.try_lock();
  const bool boost_second = lock_b.try_lock();
  std::printf("second writer lock in the same process: flock %s, boost file_lock %s\n",
              flock_first && !flock_second ? "refused (Busy)" : "GRANTED",
              boost_first && !boost_second ? "refused (Busy)" : "GRANTED");
}

}  // namespace

int main(int argc, char** argv) {
  PrintLockSemantics();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::filesystem::remove(TestFile());
  return 0;
}
