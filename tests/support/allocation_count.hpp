#pragma once
// Counts heap allocations by interposing malloc, calloc and realloc (glibc): that catches
// Eigen's storage, which calls std::malloc directly, as well as operator new, which calls
// malloc. The definitions replace the C library's for the whole test binary, so include this
// header in exactly one source file of a binary.
#include <atomic>
#include <cstddef>

namespace torq::test {
inline std::atomic<long> g_allocations{0};
/// The number of allocations since the binary started.
inline long allocation_count() { return g_allocations.load(); }
}  // namespace torq::test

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
