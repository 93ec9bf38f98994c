#pragma once
// Process-wide memory policy for the programs that solve (the command line, the benchmarks).

namespace torq {

/// Makes the C library keep freed memory for reuse rather than give it back to the system
/// (glibc: no separate mappings for large blocks, no trimming of the heap). MUMPS allocates
/// its workspace, ten times its estimate by Ipopt's default, for every factorization; given
/// back each time, it is faulted in afresh by the next one, which cost the ANYmal jump a
/// quarter of its solve time (490 000 page faults). A smaller workspace avoids that too but
/// makes MUMPS compact and refactorize more often. The setting is process-wide, so the
/// library never makes it by itself: `torq` and the solve benchmarks call this once at start.
void retain_freed_memory();

/// Backs the first `bytes` of the heap with transparent huge pages where the kernel offers
/// them on request (/sys/kernel/mm/transparent_hugepage/enabled: madvise or always): the heap
/// is grown by that much once (virtual memory only; nothing is touched) and advised
/// MADV_HUGEPAGE, so that memory touched for the first time costs a fault per 2 MB instead
/// of one per 4 KB. Call it after retain_freed_memory() (which keeps every allocation on the
/// heap and the heap from shrinking back) and before the first large allocation. Returns
/// the number of bytes advised (0 where the system or the C library offers no such thing).
long back_heap_with_huge_pages(long bytes);

}  // namespace torq
