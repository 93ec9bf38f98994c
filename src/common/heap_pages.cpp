#include "torq/common/heap_pages.hpp"

#include <cstdint>
#include <cstdlib>
#include <limits>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#if defined(__GLIBC__) && defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace torq {

void retain_freed_memory() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
#endif
}

long back_heap_with_huge_pages(long bytes) {
#if defined(__GLIBC__) && defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHugePage = std::uintptr_t(2) << 20;
  auto* const start = static_cast<char*>(sbrk(0));
  // One allocation grows the heap by `bytes` (malloc takes it from the heap when mmap is off,
  // as retain_freed_memory() sets); freed, it stays the heap's (no trimming).
  void* block = std::malloc(static_cast<std::size_t>(bytes));
  if (!block) return 0;
  auto* const end = static_cast<char*>(sbrk(0));
  std::free(block);
  const std::uintptr_t first =
      (reinterpret_cast<std::uintptr_t>(start) + kHugePage - 1) & ~(kHugePage - 1);
  const std::uintptr_t last = reinterpret_cast<std::uintptr_t>(end) & ~(kHugePage - 1);
  if (last <= first) return 0;
  if (madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE) != 0) return 0;
  return static_cast<long>(last - first);
#else
  (void)bytes;
  return 0;
#endif
}

}  // namespace torq
