// phasemesh/internal/huge_pages.h -- asking the kernel for transparent huge
// pages under a large buffer before it is first written. Not documented API.
//
// On Linux a buffer of many megabytes is mapped page by page as it is first
// touched, and on virtual machines each 4 KiB page fault is costly: zeroing a
// 100 MB std::vector was measured at 0.25 s on the benchmark machine, 0.014 s
// with MADV_HUGEPAGE and MADV_POPULATE_WRITE (3.7 MB: 0.010 s, 0.003 s).
// advise_huge_pages() gives that advice for [data, data + bytes) (huge pages
// for the whole 2 MiB pages inside it, then every page mapped at once);
// elsewhere, or where the kernel declines, it does nothing, and nothing else
// changes. Only for memory that is about to be written in full.
#ifndef PHASEMESH_INTERNAL_HUGE_PAGES_H
#define PHASEMESH_INTERNAL_HUGE_PAGES_H

#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace phasemesh {
namespace internal {

inline void advise_huge_pages(const void* data, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t huge = std::uintptr_t(1) << 21, page = 4096;
  if (bytes < 16 * page) return;
  const std::uintptr_t begin = (std::uintptr_t(data) + huge - 1) & ~(huge - 1);
  const std::uintptr_t end = (std::uintptr_t(data) + bytes) & ~(huge - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
  // Then map every page at once (Linux >= 5.14; older kernels refuse the
  // advice and the pages are mapped as they are touched).
  constexpr int populate_write = 23; // MADV_POPULATE_WRITE
  const std::uintptr_t first = (std::uintptr_t(data) + page - 1) & ~(page - 1);
  const std::uintptr_t last = (std::uintptr_t(data) + bytes) & ~(page - 1);
  if (last > first) ::madvise(reinterpret_cast<void*>(first), last - first, populate_write);
#else
  (void)data;
  (void)bytes;
#endif
}

/// `v` resized to `n` copies of `value`, its storage advised to huge pages
/// before it is written.
template <class T>
void assign_in_huge_pages(std::vector<T>& v, std::size_t n, const T& value) {
  std::vector<T>().swap(v);
  v.reserve(n);
  advise_huge_pages(v.data(), n * sizeof(T));
  v.assign(n, value);
}

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_HUGE_PAGES_H
