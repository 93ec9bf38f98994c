#include "command_line.hpp"

#include <charconv>
#include <filesystem>
#include <system_error>

#include "torq/common/error.hpp"

namespace torq::cli {

std::string ArgumentReader::value_of(const Option& option) {
  if (option.inline_value) return *option.inline_value;
  if (done()) fail("option " + option.name + " needs a value");
  return next();
}

void ArgumentReader::expect_no_value(const Option& option) const {
  if (option.inline_value) fail("option " + option.name + " takes no value");
}

bool is_help_flag(std::string_view argument) { return argument == "--help" || argument == "-h"; }

bool looks_like_option(std::string_view argument) {
  return argument.size() > 1 && argument.front() == '-';
}

Option split_option(const std::string& argument) {
  const auto equals = argument.find('=');
  if (!argument.starts_with("--") || equals == std::string::npos) return {argument, std::nullopt};
  return {argument.substr(0, equals), argument.substr(equals + 1)};
}

std::optional<std::uint32_t> parse_seed(std::string_view text) {
  std::uint32_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

std::filesystem::path create_output_directory(const std::string& out) {
  namespace fs = std::filesystem;
  const fs::path directory(out);
  std::error_code error;
  fs::create_directories(directory, error);
  if (error || !fs::is_directory(directory))
    throw InputError(out + ": --out: cannot create the output directory" +
                     (error ? ": " + error.message() : ""));
  return directory;
}

}  // namespace torq::cli
