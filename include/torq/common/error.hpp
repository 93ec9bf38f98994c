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

/// A broken internal invariant: a bug in torq, not in the input. Thrown rather than aborting,
/// so that a caller that embeds torq (the Python bindings, a long-running program) survives
/// it and can report it; the command line reports it as an internal error (exit 3).
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

}  // namespace torq
