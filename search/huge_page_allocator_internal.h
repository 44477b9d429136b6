// An allocator for the large arrays of a PoseIndex (its rows and boxes, tens
// of bytes to a kilobyte per frame over millions of frames): blocks of 2 MiB
// or more are aligned to 2 MiB and advised MADV_HUGEPAGE, so that the kernel
// backs them with huge pages where transparent huge pages are enabled (the
// usual "madvise" setting). A search touches a few kilobytes at random places
// of them: with 4 KiB pages nearly every touch is a TLB miss, and filling the
// rows at Build faults once per 4 KiB. Smaller blocks, and kernels without
// huge pages, get ordinary memory. Internal to select/.
#pragma once

#include <sys/mman.h>

#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

namespace mocapdb::internal {

template <class T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr size_t kHugePage = size_t{2} << 20;

  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) {}

  T* allocate(size_t n) {
    if (n > static_cast<size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    const size_t bytes = n * sizeof(T);
    if (bytes < kHugePage) {
      if (void* p = std::malloc(bytes == 0 ? 1 : bytes)) return static_cast<T*>(p);
      throw std::bad_alloc();
    }
    const size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    void* p = std::aligned_alloc(kHugePage, rounded);
    if (p == nullptr) throw std::bad_alloc();
    ::madvise(p, rounded, MADV_HUGEPAGE);  // advice only: without it, ordinary pages
    return static_cast<T*>(p);
  }
  void deallocate(T* p, size_t) { std::free(p); }

  template <class U>
  bool operator==(const HugePageAllocator<U>&) const {
    return true;
  }
};

// The PoseIndex's rows and boxes.
using IndexFloats = std::vector<float, HugePageAllocator<float>>;

}  // namespace mocapdb::internal
