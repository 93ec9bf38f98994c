#pragma once
// Size checks at the API boundary: wrong sizes are a user error, reported by name.
#include <stdexcept>
#include <string>

namespace torq {

inline void check_size(long actual, long expected, const char* what) {
  if (actual != expected)
    throw std::invalid_argument(std::string(what) + ": expected " + std::to_string(expected) +
                                " entries, got " + std::to_string(actual));
}

}  // namespace torq
