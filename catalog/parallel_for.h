// Runs fn(0) .. fn(count - 1) on up to the machine's hardware threads; the
// catalog's fan-out over its shards. Returns when every call has returned.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace mocapdb {

template <typename Fn>
void ParallelFor(size_t count, const Fn& fn) {
  const size_t threads =
      std::min<size_t>(count, std::max<unsigned>(1, std::thread::hardware_concurrency()));
  if (threads <= 1) {
    for (size_t i = 0; i < count; ++i) fn(i);
    return;
  }
  std::atomic<size_t> next{0};
  std::vector<std::jthread> workers;
  workers.reserve(threads);
  for (size_t t = 0; t < threads; ++t) {
    workers.emplace_back([&] {
      for (size_t i = next++; i < count; i = next++) fn(i);
    });
  }
}

}  // namespace mocapdb
