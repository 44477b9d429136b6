// IndexArray: one of a PoseIndex's large arrays (rows, boxes, the leaf order),
// read-only, either owned (built in memory) or borrowed from the mapped pose
// index section of a Database (spec/features.md section 7), which must then
// outlive it. A search reads both alike through data() and size(). Moving one
// keeps its data where it is (an owned vector's buffer moves with it), so
// pointers taken from data() stay valid; copying is not allowed. Internal to
// search/.
#pragma once

#include <cstddef>
#include <span>
#include <utility>
#include <vector>

#include "search/huge_page_allocator_internal.h"

namespace mocapdb::internal {

template <class T>
class IndexArray {
 public:
  using Owned = std::vector<T, HugePageAllocator<T>>;

  IndexArray() = default;
  explicit IndexArray(Owned owned) : owned_(std::move(owned)), view_(owned_) {}
  static IndexArray Borrow(std::span<const T> mapped) {
    IndexArray array;
    array.view_ = mapped;
    return array;
  }
  IndexArray(IndexArray&& other) noexcept
      : owned_(std::move(other.owned_)), view_(std::exchange(other.view_, {})) {}
  IndexArray& operator=(IndexArray&& other) noexcept {
    owned_ = std::move(other.owned_);
    view_ = std::exchange(other.view_, {});
    return *this;
  }
  IndexArray(const IndexArray&) = delete;
  IndexArray& operator=(const IndexArray&) = delete;

  const T* data() const { return view_.data(); }
  size_t size() const { return view_.size(); }
  bool empty() const { return view_.empty(); }
  const T& operator[](size_t i) const { return view_[i]; }
  std::span<const T> span() const { return view_; }

 private:
  Owned owned_;
  std::span<const T> view_;
};

}  // namespace mocapdb::internal
