// Big fresh buffers fault in one 4 KiB page at a time: a million-row log's columns are
// 25,000 page faults, which on a virtual machine cost more than parsing them
// (bench/README.md). A buffer about to be filled is populated in one call instead, and one of
// megabytes is asked for transparent huge pages (2 MiB; honoured where THP is in
// "madvise" mode, Debian's default; ignored where it is off).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <vector>

#include <sys/mman.h>

namespace magnav {

inline void advise_huge_pages(const void* p, std::size_t bytes) {
  constexpr std::size_t kHuge = std::size_t{1} << 21, kPage = 4096, kPopulateFrom = std::size_t{1} << 16;
  if (bytes < kPopulateFrom) return;  // a few pages: their faults cost less than the call
  const auto at = reinterpret_cast<std::uintptr_t>(p);
  if (bytes >= 2 * kHuge) {  // room for a whole huge page after alignment
    const auto begin = (at + kHuge - 1) & ~(kHuge - 1), end = (at + bytes) & ~(kHuge - 1);
    if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
  }
#ifdef MADV_POPULATE_WRITE
  // The whole buffer's pages in one call (Linux 5.14+), huge where they can be: not one
  // trap per 4 KiB page. The buffer is about to be filled, so nothing is committed that
  // would not be. Older kernels refuse: no harm.
  const auto first = (at + kPage - 1) & ~(kPage - 1), last = (at + bytes) & ~(kPage - 1);
  if (last > first) ::madvise(reinterpret_cast<void*>(first), last - first, MADV_POPULATE_WRITE);
#endif
}

// v.reserve(n), with the buffer advised as above.
template <class Vector>
void reserve_with_huge_pages(Vector& v, std::size_t n) {
  v.reserve(n);
  advise_huge_pages(v.data(), v.capacity() * sizeof(*v.data()));
}

// An allocator for a log's columns, whose first touch costs as much as their parsing: a
// buffer of a megabyte or more is placed on 2 MiB boundaries and rounded up to whole 2 MiB
// pages, all of it asked for transparent huge pages. (A buffer malloc maps starts 16 bytes
// into a 4 KiB page: only the huge pages wholly inside it can be huge, and its ragged ends,
// a huge page's worth on average, fault in 4 KiB at a time: ~1 ms a megabyte on the
// virtual machines measured, against ~0.1 in huge pages.)
template <class T>
struct ColumnAllocator {
  using value_type = T;
  static constexpr std::size_t kHuge = std::size_t{1} << 21, kAlignFrom = std::size_t{1} << 20;
  ColumnAllocator() = default;
  template <class U>
  ColumnAllocator(const ColumnAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kAlignFrom) {
      if (void* p = std::malloc(bytes)) return static_cast<T*>(p);
      throw std::bad_alloc();
    }
    const std::size_t whole = (bytes + kHuge - 1) & ~(kHuge - 1);
    void* p = std::aligned_alloc(kHuge, whole);
    if (!p) throw std::bad_alloc();
    ::madvise(p, whole, MADV_HUGEPAGE);  // refused where THP is off: no harm
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t) noexcept { std::free(p); }
  friend bool operator==(const ColumnAllocator&, const ColumnAllocator&) { return true; }
};
template <class T>
using Column = std::vector<T, ColumnAllocator<T>>;

}  // namespace magnav
