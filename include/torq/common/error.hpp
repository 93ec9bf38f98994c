#pragma once
#include <stdexcept>
#include <string>

namespace torq {

/// Bad user input (a file, a field, an option). The message names it and what was expected.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A file the user named that does not exist: an InputError that callers can tell apart (the
/// Python bindings raise FileNotFoundError for it, ValueError for any other InputError).
class MissingFileError : public InputError {
 public:
  using InputError::InputError;
};

}  // namespace torq
