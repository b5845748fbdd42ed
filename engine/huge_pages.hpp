// Storage for the per-disk and per-pair arrays of large states. A step streams a dozen of
// them; at N = 150000 that is thousands of 4 KiB pages, more than the TLB holds, so every
// block of 1 MiB and more is 2 MiB-aligned, rounded up to whole 2 MiB pages and advised as
// transparent huge pages (Linux madvise; Debian's default THP mode honours it). The advice
// changes nothing but the page size: without THP the memory is the same, in 4 KiB pages.
// Small states (the paper's 1500 disks) get their blocks from operator new as usual.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

#include <sys/mman.h>

namespace clogmap::engine {

template <typename T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr std::size_t kPage = std::size_t{2} << 20;
  static constexpr std::size_t kFromBytes = std::size_t{1} << 20;

  HugePageAllocator() = default;
  template <typename U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kFromBytes) return static_cast<T*>(::operator new(bytes));
    const std::size_t rounded = (bytes + kPage - 1) / kPage * kPage;
    void* block = std::aligned_alloc(kPage, rounded);
    if (block == nullptr) throw std::bad_alloc();
    madvise(block, rounded, MADV_HUGEPAGE);  // advice: refused, the block is as good in small pages
    return static_cast<T*>(block);
  }
  void deallocate(T* block, std::size_t n) noexcept {
    if (n * sizeof(T) < kFromBytes)
      ::operator delete(block);
    else
      std::free(block);
  }
  friend bool operator==(const HugePageAllocator&, const HugePageAllocator&) noexcept { return true; }
};

template <typename T>
using HugePageVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace clogmap::engine
