#pragma once
// Counts heap allocations by interposing malloc, calloc and realloc (glibc): that catches
// Eigen's storage, which calls std::malloc directly, as well as operator new, which calls
// malloc. The definitions replace the C library's for the whole test binary, so include this
// header in exactly one source file of a binary.
#include <atomic>
#include <cstddef>

// AddressSanitizer replaces malloc itself: memory from glibc's would then reach its free.
// Under it nothing is interposed and the tests that count skip themselves.
#if defined(__SANITIZE_ADDRESS__)
#define TORQ_COUNTS_ALLOCATIONS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TORQ_COUNTS_ALLOCATIONS 0
#endif
#endif
#ifndef TORQ_COUNTS_ALLOCATIONS
#define TORQ_COUNTS_ALLOCATIONS 1
#endif

namespace torq::test {
inline std::atomic<long> g_allocations{0};
/// The number of allocations since the binary started.
inline long allocation_count() { return g_allocations.load(); }
/// Whether this build counts them (not under AddressSanitizer).
constexpr bool allocations_counted() { return TORQ_COUNTS_ALLOCATIONS; }
}  // namespace torq::test

#if TORQ_COUNTS_ALLOCATIONS

// glibc's own entry points, which the definitions below forward to.
extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* __libc_calloc(std::size_t count, std::size_t size);
extern "C" void* __libc_realloc(void* p, std::size_t size);

extern "C" void* malloc(std::size_t size) noexcept {
  ++torq::test::g_allocations;
  return __libc_malloc(size);
}
extern "C" void* calloc(std::size_t count, std::size_t size) noexcept {
  ++torq::test::g_allocations;
  return __libc_calloc(count, size);
}
extern "C" void* realloc(void* p, std::size_t size) noexcept {
  ++torq::test::g_allocations;
  return __libc_realloc(p, size);
}
#endif  // TORQ_COUNTS_ALLOCATIONS
