#pragma once
// HugePageAllocator<T>: std::allocator replacement for the map's large flat arrays (private).
//
// A query of a 1e6-voxel map touches one random cache line of a tens-of-MB array; with 4 KiB
// pages that costs a TLB miss (a page walk, expensive under virtualisation) on top of the cache
// miss. Blocks of at least kHugePageBytes are therefore mapped fresh (anonymous mmap, 2 MiB-
// aligned) and advised as transparent huge pages (madvise(MADV_HUGEPAGE)) *before* first
// touch, so every 2 MiB of them faults in as one huge page when THP is enabled ("always" or
// "madvise"). Memory recycled by malloc would already be faulted in as 4 KiB pages, which the
// advice does not change (measured: a 1e6-voxel query took 109 ns after other benchmarks had
// freed memory, against 31 ns on fresh memory). Smaller blocks, every block off Linux and
// every block under AddressSanitizer (see below) use ordinary operator new. Behaviour is
// identical either way; only speed differs.

#include <cstddef>
#include <cstdint>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

// Under AddressSanitizer every block comes from operator new, so ASan still sees overflows of
// these arrays (it does not track memory mapped directly).
#if defined(__linux__) && defined(MADV_HUGEPAGE) && !defined(__SANITIZE_ADDRESS__)
#define VANTAGE_MAP_HUGE_PAGES 1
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
#if defined(VANTAGE_MAP_HUGE_PAGES)
    if (bytes >= kHugePageBytes) {
      const std::size_t rounded = RoundUp(bytes);
      // Over-map by one huge page, then trim to a 2 MiB-aligned range.
      const std::size_t mapped = rounded + kHugePageBytes;
      void* raw =
          ::mmap(nullptr, mapped, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
      if (raw == MAP_FAILED) throw std::bad_alloc();
      const auto begin = reinterpret_cast<std::uintptr_t>(raw);
      const std::uintptr_t aligned = (begin + kHugePageBytes - 1) & ~(kHugePageBytes - 1);
      if (aligned > begin) ::munmap(raw, aligned - begin);
      const std::uintptr_t end = begin + mapped, used_end = aligned + rounded;
      // Aligning an mmap address needs integer arithmetic on it (performance-no-int-to-ptr).
      if (end > used_end) ::munmap(reinterpret_cast<void*>(used_end), end - used_end);  // NOLINT(performance-no-int-to-ptr)
      ::madvise(reinterpret_cast<void*>(aligned), rounded, MADV_HUGEPAGE);  // NOLINT(performance-no-int-to-ptr): a hint only
      return reinterpret_cast<T*>(aligned);  // NOLINT(performance-no-int-to-ptr)
    }
#endif
    return static_cast<T*>(::operator new(bytes));
  }

  void deallocate(T* p, [[maybe_unused]] std::size_t n) noexcept {
#if defined(VANTAGE_MAP_HUGE_PAGES)
    if (n * sizeof(T) >= kHugePageBytes) {
      ::munmap(p, RoundUp(n * sizeof(T)));
      return;
    }
#endif
    ::operator delete(p);
  }

  static std::size_t RoundUp(std::size_t bytes) {
    return (bytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
  }

  template <typename U>
  friend bool operator==(const HugePageAllocator&, const HugePageAllocator<U>&) {
    return true;
  }
};

}  // namespace vantage::internal
