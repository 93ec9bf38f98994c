#pragma once
// A variable set of the NLP: a contiguous range of columns of the decision vector x (for
// example q at knot 3). Constraint blocks describe their Jacobian and Hessian per variable
// set, with column indices local to it, so moving variables never breaks a derivative.
#include <string>

#include "torq/common/error.hpp"
#include "torq/spatial/types.hpp"

namespace torq {

struct VariableBlock {
  int offset = 0;  // first column in x
  int size = 0;

  int end() const { return offset + size; }
  bool empty() const { return size == 0; }
  /// The columns [first, first + count) of this set, in local indices.
  VariableBlock sub(int first, int count) const {
    // Checked in every build: a wrong index would read another variable's entries silently.
    if (first < 0 || count < 0 || first + count > size)
      throw InternalError("torq: internal error: columns [" + std::to_string(first) + ", " +
                          std::to_string(first + count) + ") of a variable block of " +
                          std::to_string(size));
    return {offset + first, count};
  }
  bool operator==(const VariableBlock&) const = default;
};

/// The entries of x that a variable block covers.
inline auto segment(const VectorX<double>& x, VariableBlock block) {
  return x.segment(block.offset, block.size);
}

}  // namespace torq
