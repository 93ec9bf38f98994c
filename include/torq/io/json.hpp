#pragma once
// JSON in and out for torq's files (solutions, states): reading user files with messages that
// name the file and the field, converting Eigen vectors and matrices, and writing output
// files atomically. The command line, the simulator and bindings share them.
#include <cstddef>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "torq/spatial/types.hpp"

namespace torq::io {

/// Keeps keys in the order they were written: output reads in a logical order, and input
/// errors are reported in file order.
using Json = nlohmann::ordered_json;

/// Where a JSON value sits: the file and the path of the field, e.g. state.json and
/// contacts[1].force. Every input error is thrown through it, so every message names both.
class JsonLocation {
 public:
  explicit JsonLocation(std::string source) : source_(std::move(source)) {}

  JsonLocation key(std::string_view name) const;
  JsonLocation index(std::size_t i) const;
  const std::string& source() const { return source_; }

  /// Throws InputError "<file>: <field>: <what>".
  [[noreturn]] void fail(const std::string& what) const;

 private:
  std::string source_;
  std::string field_;
};

/// Parses a JSON file. Throws InputError naming the file for a missing file, malformed JSON
/// or a key given twice in one object (which JSON parsers otherwise resolve silently).
Json read_json_file(const std::string& path);
/// The same for JSON text already read; `source` names it in messages.
Json parse_json_text(const std::string& text, const std::string& source);

/// Short description of a JSON value for messages: `the string "nan"`, `an array`, ...
std::string describe_json_value(const Json& value);

/// Throws at the first key of `object` not in `allowed`, naming it.
void reject_unknown_keys(const Json& object, const JsonLocation& where,
                         std::initializer_list<std::string_view> allowed);

/// An array of exactly `expected_size` finite numbers. `size_note` follows the expected count
/// in the message ("for a point contact").
VectorX<double> read_finite_numbers(const Json& value, const JsonLocation& where, int expected_size,
                                    std::string_view size_note = "");
/// An array of any length of finite numbers.
VectorX<double> read_finite_numbers(const Json& value, const JsonLocation& where);

std::string read_string(const Json& value, const JsonLocation& where);

/// A number, or null when it is not finite (JSON has no infinity or NaN).
Json number_or_null(double x);
Json to_json(const VectorX<double>& x);
/// A matrix as an array of rows.
Json to_json(const MatrixX<double>& m);

/// Indented JSON text; invalid UTF-8 in names (from a URDF) is replaced, never an error.
std::string to_text(const Json& json);

/// Writes `text` to `path` through a temporary file in the same directory and a rename, so
/// that the file is either complete or untouched. Throws InputError naming the path.
void write_file_atomically(const std::string& path, const std::string& text);

/// Removes the temporary file write_file_atomically is writing, if it is writing one; safe to
/// call from a signal handler (a process that ends on a signal leaves no stray file).
void remove_temporary_output_file();

}  // namespace torq::io
