// torq_fuzz_seeds DIR: writes every reader's seed files (the shipped files, and the states
// and solutions the mutation test starts from) to DIR/READER/, as the fuzzers' corpora.
#include <filesystem>
#include <fstream>
#include <iostream>

#include "fuzz/reader_harness.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: torq_fuzz_seeds DIR\n";
    return 2;
  }
  for (const std::string& name : torq::fuzz::reader_names()) {
    const torq::fuzz::Reader reader = torq::fuzz::reader_named(name, TORQ_SOURCE_DIR);
    const std::filesystem::path folder = std::filesystem::path(argv[1]) / name;
    std::filesystem::create_directories(folder);
    for (std::size_t s = 0; s < reader.seed_texts.size(); ++s)
      std::ofstream(folder / ("seed-" + std::to_string(s))) << reader.seed_texts[s];
    std::cout << folder.string() << ": " << reader.seed_texts.size() << " seeds\n";
  }
  return 0;
}
