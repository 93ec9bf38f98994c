#pragma once
// Seeded mutations of a text file for the readers' robustness tests: byte edits (bit flips,
// special characters, deleted, repeated or cut-off spans) and edits that know a little of
// the formats (numbers replaced by extreme or non-finite ones, lines deleted, repeated or
// swapped, names exchanged), so that most mutants still parse far enough to reach the
// field checks behind the parser. The same seed gives the same mutant on every platform:
// only std::mt19937's raw output is used, never a standard distribution.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace torq::fuzz {

class InputMutator {
 public:
  explicit InputMutator(std::uint32_t seed) : random_(seed) {}

  /// `text` with one to four edits.
  std::string mutate(std::string text);

 private:
  /// Uniform enough in [0, n) for n much smaller than 2^32; 0 for n = 0.
  std::size_t below(std::size_t n) { return n == 0 ? 0 : random_() % n; }

  void flip_bit(std::string& text);
  void put_special_character(std::string& text);
  void delete_span(std::string& text);
  void repeat_span(std::string& text);
  void cut_off(std::string& text);
  void replace_number(std::string& text);
  void delete_line(std::string& text);
  void repeat_line(std::string& text);
  void swap_lines(std::string& text);
  void exchange_names(std::string& text);

  std::mt19937 random_;
};

/// Every span of `text` that reads as a number (sign, digits, point, exponent).
std::vector<std::pair<std::size_t, std::size_t>> number_spans(const std::string& text);

}  // namespace torq::fuzz
