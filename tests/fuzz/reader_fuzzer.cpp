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

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const torq::fuzz::ReaderOutcome outcome = torq::fuzz::check_reader(reader(), text);
  if (outcome.kind == torq::fuzz::ReaderOutcome::Failed) {
    std::fprintf(stderr, "torq fuzz %s: %s\n", TORQ_FUZZ_READER, outcome.message.c_str());
    std::abort();
  }
  return 0;
}
