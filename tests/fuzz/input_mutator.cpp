#include "fuzz/input_mutator.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <string_view>

namespace torq::fuzz {
namespace {

// Characters that mean something to XML, YAML or JSON, and bytes that are not text.
constexpr std::string_view kSpecialCharacters("<>\"'/=:{}[],-.+#&*!|%?@`~ \t\n\r\\\0\x7f\xff", 33);

// Numbers a reader must reject or survive: non-finite in every spelling the three formats
// have, beyond double and int, negative, zero, subnormal, hexadecimal, not a number at all.
constexpr std::array<std::string_view, 30> kNumbers = {"0",
                                                       "-0",
                                                       "-1",
                                                       "1e308",
                                                       "-1e308",
                                                       "1e-320",
                                                       "1e999",
                                                       "-1e999",
                                                       "nan",
                                                       "NaN",
                                                       "inf",
                                                       "-inf",
                                                       ".nan",
                                                       ".inf",
                                                       "-.inf",
                                                       "Infinity",
                                                       "2147483647",
                                                       "2147483648",
                                                       "-2147483649",
                                                       "9223372036854775808",
                                                       "18446744073709551616",
                                                       "1000000",
                                                       "0x10",
                                                       "1.5",
                                                       "3",
                                                       "",
                                                       "1 2",
                                                       "-",
                                                       "1e",
                                                       "100000"};

bool is_number_character(char c) {
  return std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+' ||
         c == 'e' || c == 'E';
}

bool is_name_character(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

/// The [begin, end) of every line, its newline excluded.
std::vector<std::pair<std::size_t, std::size_t>> line_spans(const std::string& text) {
  std::vector<std::pair<std::size_t, std::size_t>> lines;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find('\n', begin), text.size());
    lines.emplace_back(begin, end);
    begin = end + 1;
  }
  return lines;
}

/// Every word of letters, digits and underscores that starts with a letter.
std::vector<std::pair<std::size_t, std::size_t>> name_spans(const std::string& text) {
  std::vector<std::pair<std::size_t, std::size_t>> names;
  for (std::size_t i = 0; i < text.size();) {
    if (!std::isalpha(static_cast<unsigned char>(text[i]))) {
      ++i;
      continue;
    }
    std::size_t end = i;
    while (end < text.size() && is_name_character(text[end])) ++end;
    names.emplace_back(i, end);
    i = end;
  }
  return names;
}

}  // namespace

std::vector<std::pair<std::size_t, std::size_t>> number_spans(const std::string& text) {
  std::vector<std::pair<std::size_t, std::size_t>> numbers;
  for (std::size_t i = 0; i < text.size();) {
    if (!std::isdigit(static_cast<unsigned char>(text[i])) ||
        (i > 0 && is_name_character(text[i - 1]))) {
      ++i;
      continue;
    }
    std::size_t begin = i;
    if (begin > 0 && (text[begin - 1] == '-' || text[begin - 1] == '+')) --begin;
    std::size_t end = i;
    while (end < text.size() && is_number_character(text[end])) ++end;
    numbers.emplace_back(begin, end);
    i = end;
  }
  return numbers;
}

std::string InputMutator::mutate(std::string text) {
  const std::size_t edits = 1 + below(4);
  for (std::size_t e = 0; e < edits; ++e) {
    switch (below(10)) {
      case 0:
        flip_bit(text);
        break;
      case 1:
        put_special_character(text);
        break;
      case 2:
        delete_span(text);
        break;
      case 3:
        repeat_span(text);
        break;
      case 4:
        // Rarer than the others: a cut-off file rarely gets past the parser.
        if (below(3) == 0)
          cut_off(text);
        else
          replace_number(text);
        break;
      case 5:
      case 6:
        replace_number(text);
        break;
      case 7:
        delete_line(text);
        break;
      case 8:
        below(2) == 0 ? repeat_line(text) : swap_lines(text);
        break;
      default:
        exchange_names(text);
        break;
    }
  }
  return text;
}

void InputMutator::flip_bit(std::string& text) {
  if (text.empty()) return;
  text[below(text.size())] ^= static_cast<char>(1 << below(8));
}

void InputMutator::put_special_character(std::string& text) {
  const char c = kSpecialCharacters[below(kSpecialCharacters.size())];
  const std::size_t at = below(text.size() + 1);
  if (below(2) == 0 && at < text.size())
    text[at] = c;
  else
    text.insert(at, 1, c);
}

void InputMutator::delete_span(std::string& text) {
  const std::size_t at = below(text.size());
  text.erase(at, 1 + below(16));
}

void InputMutator::repeat_span(std::string& text) {
  if (text.empty()) return;
  const std::size_t at = below(text.size());
  const std::string span = text.substr(at, 1 + below(64));
  text.insert(below(text.size() + 1), span);
}

void InputMutator::cut_off(std::string& text) { text.resize(below(text.size() + 1)); }

void InputMutator::replace_number(std::string& text) {
  const auto numbers = number_spans(text);
  if (numbers.empty()) return put_special_character(text);
  const auto [begin, end] = numbers[below(numbers.size())];
  text.replace(begin, end - begin, kNumbers[below(kNumbers.size())]);
}

void InputMutator::delete_line(std::string& text) {
  const auto lines = line_spans(text);
  const auto [begin, end] = lines[below(lines.size())];
  text.erase(begin, std::min(end + 1, text.size()) - begin);
}

void InputMutator::repeat_line(std::string& text) {
  const auto lines = line_spans(text);
  const auto [begin, end] = lines[below(lines.size())];
  const std::string line = text.substr(begin, end - begin) + "\n";
  text.insert(lines[below(lines.size())].first, line);
}

void InputMutator::swap_lines(std::string& text) {
  const auto lines = line_spans(text);
  auto first = lines[below(lines.size())], second = lines[below(lines.size())];
  if (first.first > second.first) std::swap(first, second);
  if (first.second >= second.first) return;  // the same line
  const std::string a = text.substr(first.first, first.second - first.first);
  const std::string b = text.substr(second.first, second.second - second.first);
  // The later one first, so that the earlier offsets stay valid.
  text.replace(second.first, b.size(), a);
  text.replace(first.first, a.size(), b);
}

void InputMutator::exchange_names(std::string& text) {
  const auto names = name_spans(text);
  if (names.size() < 2) return flip_bit(text);
  const auto [begin, end] = names[below(names.size())];
  const auto [other_begin, other_end] = names[below(names.size())];
  text.replace(begin, end - begin, text.substr(other_begin, other_end - other_begin));
}

}  // namespace torq::fuzz
