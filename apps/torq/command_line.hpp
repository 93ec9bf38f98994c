#pragma once
// Command-line plumbing shared by the commands: usage errors and an argument reader.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "torq/common/number_text.hpp"

namespace torq::cli {

/// A command line torq cannot make sense of (exit code 2). `command` is the command whose
/// --help the message points to, e.g. "torq model eval".
class UsageError : public std::runtime_error {
 public:
  explicit UsageError(const std::string& message, std::string command = "torq")
      : std::runtime_error(message), command_(std::move(command)) {}
  const std::string& command() const { return command_; }

 private:
  std::string command_;
};

/// An option as given: "--name=value" is {"--name", "value"}; "--name" has no inline value.
struct Option {
  std::string name;
  std::optional<std::string> inline_value;
};

/// The arguments of one command, read front to back.
class ArgumentReader {
 public:
  ArgumentReader(std::vector<std::string> arguments, std::string command)
      : arguments_(std::move(arguments)), command_(std::move(command)) {}

  bool done() const { return next_ == arguments_.size(); }
  std::string next() { return arguments_.at(next_++); }

  /// The value of `option`: its inline "=value", else the next argument.
  std::string value_of(const Option& option);
  /// A flag takes no value: "--json=yes" is a usage error.
  void expect_no_value(const Option& option) const;

  const std::string& command() const { return command_; }
  [[noreturn]] void fail(const std::string& message) const { throw UsageError(message, command_); }

 private:
  std::vector<std::string> arguments_;
  std::size_t next_ = 0;
  std::string command_;
};

bool is_help_flag(std::string_view argument);
/// "-x" or "--xyz"; a lone "-" is not an option.
bool looks_like_option(std::string_view argument);
Option split_option(const std::string& argument);

/// The whole of `text` as a decimal integer in [0, 2^32 - 1] (a std::mt19937 seed).
std::optional<std::uint32_t> parse_seed(std::string_view text);

/// Creates the --out directory DIR (and its parents) before any work starts, so that a bad
/// --out fails at once rather than after minutes of solving or simulating. Throws
/// InputError naming it.
std::filesystem::path create_output_directory(const std::string& out);

}  // namespace torq::cli
