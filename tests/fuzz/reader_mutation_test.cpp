// Every reader of torq's input files fed thousands of seeded mutations of the shipped files
// (input_mutator.hpp): each mutant must be read, or rejected with an InputError that names
// the file; never another exception, a crash or a hang. A failing mutant is written to
// reader_mutants/ in the test's working folder, to be read again by hand or by the fuzzer.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "fuzz/input_mutator.hpp"
#include "fuzz/reader_harness.hpp"

namespace torq::fuzz {
namespace {

// Mutants per seed file: about 10 s per reader here (a task that reads loads its robot and
// lays out its clearance rows; TALOS's URDF is 2 000 lines), well under a minute under the
// sanitizers.
int mutants_per_seed(const std::string& reader) {
  if (reader == "task") return 400;
  if (reader == "urdf") return 700;
  return 1500;
}

// No mutant may take this long: anything slower is a hang (seconds; sanitizers included).
constexpr double kSlowestAllowed = 10.0;

class ReaderMutation : public ::testing::TestWithParam<std::string> {};

TEST_P(ReaderMutation, EveryMutantIsReadOrRejectedByName) {
  const Reader reader = reader_named(GetParam(), TORQ_SOURCE_DIR);
  // The seeds themselves read.
  for (const std::string& seed : reader.seed_texts)
    ASSERT_EQ(check_reader(reader, seed).kind, ReaderOutcome::Read)
        << check_reader(reader, seed).message;
  int failures = 0, rejected = 0, total = 0;
  double slowest = 0;
  for (std::size_t s = 0; s < reader.seed_texts.size(); ++s) {
    for (int m = 0; m < mutants_per_seed(reader.name); ++m, ++total) {
      // One seed per mutant, so that a failure is repeated alone from its number.
      const std::uint32_t seed = static_cast<std::uint32_t>(1000003 * s + m);
      const std::string mutant = InputMutator(seed).mutate(reader.seed_texts[s]);
      const auto start = std::chrono::steady_clock::now();
      const ReaderOutcome outcome = check_reader(reader, mutant);
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      slowest = std::max(slowest, seconds);
      rejected += outcome.kind == ReaderOutcome::Rejected;
      if (outcome.kind != ReaderOutcome::Failed && seconds <= kSlowestAllowed) continue;
      const std::filesystem::path saved =
          std::filesystem::path("reader_mutants") /
          (reader.name + "-" + std::to_string(s) + "-" + std::to_string(m) + ".txt");
      std::filesystem::create_directories(saved.parent_path());
      std::ofstream(saved) << mutant;
      ADD_FAILURE() << reader.name << " seed file " << s << ", mutant " << m << " (" << saved
                    << "): "
                    << (outcome.kind == ReaderOutcome::Failed
                            ? outcome.message
                            : "took " + std::to_string(seconds) + " s");
      if (++failures == 5) return;
    }
  }
  // The mutants must reach the readers' checks, not only the parsers': most are rejected,
  // and some still read.
  EXPECT_GT(rejected, total / 4) << "too few mutants rejected";
  EXPECT_LT(rejected, total) << "every mutant rejected: the mutations never pass the parser";
  std::cout << reader.name << ": " << total << " mutants, " << rejected << " rejected, slowest "
            << slowest << " s\n";
}

INSTANTIATE_TEST_SUITE_P(Readers, ReaderMutation, ::testing::ValuesIn(reader_names()),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace torq::fuzz
