// Big fresh buffers fault in one 4 KiB page at a time: a million-row log's columns are
// 25,000 page faults, which cost more than parsing them on a virtual machine. Asking the
// kernel for transparent huge pages (2 MiB) on such a buffer cuts that 512-fold where THP
// is in "madvise" mode (Debian's default); where it is off, the advice is ignored.
#pragma once

#include <cstddef>
#include <cstdint>

#include <sys/mman.h>

namespace magnav {

inline void advise_huge_pages(const void* p, std::size_t bytes) {
  constexpr std::size_t kHuge = std::size_t{1} << 21;
  if (bytes < 2 * kHuge) return;  // too small to hold a whole huge page after alignment
  const auto begin = (reinterpret_cast<std::uintptr_t>(p) + kHuge - 1) & ~(kHuge - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(kHuge - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

// v.reserve(n), with the buffer advised as above.
template <class Vector>
void reserve_with_huge_pages(Vector& v, std::size_t n) {
  v.reserve(n);
  advise_huge_pages(v.data(), v.capacity() * sizeof(*v.data()));
}

}  // namespace magnav
