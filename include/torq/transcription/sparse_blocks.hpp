#pragma once
// The sparsity of a constraint block, declared once per variable set (ifopt/TOWR style):
// - a JacobianBlock is a sub-block of the block's rows times the columns of one variable
//   block, dense or diagonal;
// - a HessianBlock is a block of the Hessian of the Lagrangian between two variable blocks.
//   The NLP stores the lower triangle only, so an entry above the diagonal is stored as its
//   symmetric twin, and the diagonal block of one variable block keeps its lower half.
// Structure and values walk the entries in the same order (the for_each_*_entry functions
// below), so the values can be written without any index bookkeeping in the blocks.
#include <string>

#include "torq/common/error.hpp"
#include "torq/transcription/variable_block.hpp"

namespace torq {

enum class BlockPattern { Dense, Diagonal };

struct JacobianBlock {
  int first_row = 0;  // local to the constraint block
  int rows = 0;
  VariableBlock columns;
  BlockPattern pattern = BlockPattern::Dense;  // Diagonal: rows == columns.size
};

struct HessianBlock {
  VariableBlock rows, columns;                 // equal, or disjoint
  BlockPattern pattern = BlockPattern::Dense;  // Diagonal: rows.size == columns.size
};

namespace detail {
/// Broken internal invariants are bugs, not user errors: they throw InternalError (never
/// abort, which would take an embedding process such as Python down with it).
inline void require(bool condition, const char* what) {
  if (!condition) throw InternalError(std::string("torq: internal error: ") + what);
}
}  // namespace detail

/// Calls f(i, j) for the entries of a Jacobian block: (i, j) indexes its rows and columns.
/// Dense blocks go column by column.
template <typename F>
void for_each_jacobian_entry(const JacobianBlock& block, const F& f) {
  if (block.pattern == BlockPattern::Diagonal) {
    detail::require(block.rows == block.columns.size, "diagonal Jacobian block is not square");
    for (int i = 0; i < block.rows; ++i) f(i, i);
    return;
  }
  for (int j = 0; j < block.columns.size; ++j)
    for (int i = 0; i < block.rows; ++i) f(i, j);
}

/// Calls f(i, j, row, column) for the stored entries of a Hessian block: (i, j) indexes its
/// row and column variable blocks, (row, column) is the entry of the lower triangle of the
/// NLP's Hessian that it adds to.
template <typename F>
void for_each_hessian_entry(const HessianBlock& block, const F& f) {
  const VariableBlock& a = block.rows;
  const VariableBlock& b = block.columns;
  const bool same = a == b;
  detail::require(same || a.end() <= b.offset || b.end() <= a.offset,
                  "Hessian block over overlapping variable blocks");
  auto emit = [&](int i, int j) {
    const int row = a.offset + i, column = b.offset + j;
    if (row >= column)
      f(i, j, row, column);
    else
      f(i, j, column, row);
  };
  if (block.pattern == BlockPattern::Diagonal) {
    detail::require(a.size == b.size, "diagonal Hessian block is not square");
    for (int i = 0; i < a.size; ++i) emit(i, i);
    return;
  }
  for (int j = 0; j < b.size; ++j)
    for (int i = same ? j : 0; i < a.size; ++i) emit(i, j);
}

}  // namespace torq
