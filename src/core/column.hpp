#pragma once
// Storage for the engine's per-grain columns: 64-byte aligned, each starting at its own offset within a 4 KiB
// page. The integrator streams 16 columns at once and the contact kernels gather from several; columns that all
// start at the same page offset (as glibc's large blocks do: each is mmap'd, 16 bytes past a page boundary) make
// loads wait on unrelated earlier stores whose addresses match in their low 12 bits (4K aliasing) and crowd the
// same L1 sets. On the 2-core AMD EPYC machine of 2026-12-21 that cost the one-thread chute benchmark 1.6x
// (docs/performance.md). The offsets rotate through 32 cache-line pairs of a page, so any 32 columns differ.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

namespace booming::core {

namespace detail {
// Allocates `bytes` 64-byte aligned at the next staggered page offset; releases what it returned.
void* allocateStaggered(std::size_t bytes);
void releaseStaggered(void* p) noexcept;
}  // namespace detail

template <typename T>
struct StaggeredAllocator {
  using value_type = T;
  StaggeredAllocator() = default;
  template <typename U>
  StaggeredAllocator(const StaggeredAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) { return static_cast<T*>(detail::allocateStaggered(n * sizeof(T))); }
  void deallocate(T* p, std::size_t) noexcept { detail::releaseStaggered(p); }
  friend bool operator==(const StaggeredAllocator&, const StaggeredAllocator&) { return true; }
};

// A column of per-grain values.
template <typename T>
using Column = std::vector<T, StaggeredAllocator<T>>;

}  // namespace booming::core
