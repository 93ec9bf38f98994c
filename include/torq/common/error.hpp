#pragma once
#include <stdexcept>
#include <string>

namespace torq {

/// Bad user input (a file, a field, an option). The message names it and what was expected.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace torq
