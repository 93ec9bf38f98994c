// libFuzzer target of one reader (TORQ_FUZZ_READER: urdf, srdf, task, state, solution). A
// text the reader takes or rejects with an InputError naming the file is fine; anything
// else aborts, which libFuzzer records as a crash with the input that caused it.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz/reader_harness.hpp"

namespace {

const torq::fuzz::Reader& reader() {
  static const torq::fuzz::Reader reader =
      torq::fuzz::reader_named(TORQ_FUZZ_READER, TORQ_SOURCE_DIR);
  return reader;
}

}  // namespace

// LeakSanitizer's suppressions, built in so that a plain run of the target applies them:
// Debian's urdfdom leaks the links and joints of some URDFs it rejects (shared_ptr cycles
// between a link and its parent joint), which the first minute of fuzzing the URDF reader
// finds. The same list as make sanitize's tests/fuzz/leak_suppressions.txt.
extern "C" const char* __lsan_default_suppressions() { return "leak:liburdfdom_model\n"; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const torq::fuzz::ReaderOutcome outcome = torq::fuzz::check_reader(reader(), text);
  if (outcome.kind == torq::fuzz::ReaderOutcome::Failed) {
    std::fprintf(stderr, "torq fuzz %s: %s\n", TORQ_FUZZ_READER, outcome.message.c_str());
    std::abort();
  }
  return 0;
}
