// The heap backed by transparent huge pages: where the kernel offers them on request, memory
// the program touches for the first time comes in 2 MB pages (/proc/self/smaps says so).
#include "torq/common/heap_pages.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cctype>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

namespace torq {
namespace {

/// The kernel's policy: "always", "madvise" or "never" (the bracketed word).
/// (Unused where the test is skipped at compile time: sanitized builds.)
[[maybe_unused]] std::string transparent_huge_page_policy() {
  std::ifstream file("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string line;
  std::getline(file, line);
  const auto open = line.find('['), close = line.find(']');
  return open == std::string::npos || close == std::string::npos
             ? ""
             : line.substr(open + 1, close - open - 1);
}

/// AnonHugePages of the [heap] mappings (the advice splits the heap into several), kB.
[[maybe_unused]] long heap_huge_page_kilobytes() {
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool in_heap = false;
  long kilobytes = 0;
  while (std::getline(smaps, line)) {
    if (line.empty()) continue;
    // A mapping's header starts with its address range (hex, lowercase); its fields with a
    // capitalized name.
    if (std::isxdigit(static_cast<unsigned char>(line[0])) && !std::isupper(line[0])) {
      in_heap = line.find("[heap]") != std::string::npos;
    } else if (in_heap && line.rfind("AnonHugePages:", 0) == 0) {
      std::istringstream fields(line.substr(14));
      long value = 0;
      fields >> value;
      kilobytes += value;
    }
  }
  return kilobytes;
}

[[maybe_unused]] long minor_page_faults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

/// Page faults of allocating, touching and freeing `bytes`, twice over.
[[maybe_unused]] long faults_of_two_workspaces(std::size_t bytes) {
  const long before = minor_page_faults();
  for (int round = 0; round < 2; ++round) {
    // volatile: the compiler may not elide the allocation or the writes.
    char* volatile block = static_cast<char*>(std::malloc(bytes));
    if (block == nullptr) return -1;
    for (std::size_t byte = 0; byte < bytes; byte += 4096) block[byte] = static_cast<char>(round);
    std::free(block);
  }
  return minor_page_faults() - before;
}

TEST(HeapPages, RetainedFreedMemoryIsReusedWithoutPageFaults) {
  // (AddressSanitizer's allocator quarantines freed memory instead of reusing it.)
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
  constexpr std::size_t kBytes = 64 << 20;  // a MUMPS workspace of the TALOS jump's size
  constexpr long kPages = kBytes / 4096;
  retain_freed_memory();
  const long faults = faults_of_two_workspaces(kBytes);
  ASSERT_GE(faults, 0) << "allocation failed";
  // The first round faults its pages in; the second reuses them.
  EXPECT_LT(faults, kPages + kPages / 4) << faults << " faults for " << kPages << " pages";
#else
  GTEST_SKIP() << "retain_freed_memory acts on glibc's malloc only";
#endif
}

TEST(HeapPages, FreshHeapMemoryComesInHugePages) {
#if !defined(__GLIBC__) || defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "the heap policy acts on glibc's malloc only";
#else
  const std::string policy = transparent_huge_page_policy();
  if (policy != "madvise" && policy != "always")
    GTEST_SKIP() << "transparent huge pages: '" << policy << "'";
  retain_freed_memory();  // as the programs call it first
  constexpr long kBytes = 256L << 20;
  const long advised = back_heap_with_huge_pages(kBytes);
  EXPECT_GE(advised, kBytes - (4L << 20));
  EXPECT_LE(advised, kBytes + (4L << 20));
  const long before = heap_huge_page_kilobytes();
  constexpr std::size_t kTouched = 64u << 20;
  auto* block = static_cast<char*>(std::malloc(kTouched));
  ASSERT_NE(block, nullptr);
  std::memset(block, 1, kTouched);
  const long after = heap_huge_page_kilobytes();
  long sum = 0;  // read back, so that the stores are not optimized away
  for (std::size_t i = 0; i < kTouched; i += 4096) sum += block[i];
  std::free(block);
  EXPECT_EQ(sum, static_cast<long>(kTouched / 4096));
  // Most of the 64 MB touched sit in 2 MB pages (the kernel may split a few).
  EXPECT_GE(after - before, 32L << 10) << "AnonHugePages " << before << " -> " << after << " kB";
#endif
}

}  // namespace
}  // namespace torq
