#pragma once
// Process-wide memory policy for the programs that solve (the command line, the benchmarks).

namespace torq {

/// Backs the first `bytes` of the heap with transparent huge pages where the kernel offers
/// them on request (/sys/kernel/mm/transparent_hugepage/enabled: madvise or always): the heap
/// is grown by that much once (virtual memory only; nothing is touched) and advised
/// MADV_HUGEPAGE, so that memory touched for the first time costs a fault per 2 MB instead
/// of one per 4 KB. Call it after retain_freed_memory() (which keeps every allocation on the
/// heap and the heap from shrinking back) and before the first large allocation. Returns
/// the number of bytes advised (0 where the system or the C library offers no such thing).
long back_heap_with_huge_pages(long bytes);

}  // namespace torq
