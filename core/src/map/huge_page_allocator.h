#pragma once
// HugePageAllocator<T>: std::allocator replacement for the map's large flat arrays (private).
//
// A query of a 1e6-voxel map touches one random cache line of a tens-of-MB array; with 4 KiB
// pages that costs a TLB miss (a page walk, expensive under virtualisation) on top of the cache
// miss. Blocks of at least kHugePageBytes are therefore allocated 2 MiB-aligned and advised as
// transparent huge pages (Linux madvise(MADV_HUGEPAGE); a no-op hint elsewhere or when THP is
// disabled). Smaller blocks use ordinary operator new. Behaviour is identical either way.

#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace vantage::internal {

inline constexpr std::size_t kHugePageBytes = std::size_t{2} << 20;  // x86-64 huge page: 2 MiB

template <typename T>
struct HugePageAllocator {
  using value_type = T;

  HugePageAllocator() = default;
  template <typename U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}  // NOLINT: rebinding

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kHugePageBytes) return static_cast<T*>(::operator new(bytes));
    const std::size_t rounded = (bytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
    void* p = std::aligned_alloc(kHugePageBytes, rounded);
    if (p == nullptr) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    ::madvise(p, rounded, MADV_HUGEPAGE);  // a hint: failure only means 4 KiB pages
#endif
    return static_cast<T*>(p);
  }

  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kHugePageBytes) {
      ::operator delete(p);
    } else {
      std::free(p);
    }
  }

  template <typename U>
  friend bool operator==(const HugePageAllocator&, const HugePageAllocator<U>&) {
    return true;
  }
};

}  // namespace vantage::internal
