#pragma once
// Writers through which a constraint or cost block fills its share of the NLP's Jacobian and
// Hessian values, one declared block after the other, in the order of its structure. The
// writers check the order and the sizes, so a block cannot silently write a wrong entry.
#include <span>

#include "torq/spatial/types.hpp"
#include "torq/transcription/sparse_blocks.hpp"

namespace torq {

class JacobianWriter {
 public:
  /// `values` receives the entries of `structure`, block after block.
  JacobianWriter(std::span<const JacobianBlock> structure, double* values)
      : structure_(structure), values_(values) {}

  /// The next block, dense: a rows x columns matrix.
  template <typename Derived>
  void dense(const Eigen::MatrixBase<Derived>& matrix) {
    const JacobianBlock& block = next(BlockPattern::Dense);
    detail::require(matrix.rows() == block.rows && matrix.cols() == block.columns.size,
                    "dense Jacobian block of the wrong size");
    for_each_jacobian_entry(block, [&](int i, int j) { *values_++ = matrix(i, j); });
  }

  /// The next block, diagonal: its diagonal entries.
  template <typename Derived>
  void diagonal(const Eigen::MatrixBase<Derived>& entries) {
    const JacobianBlock& block = next(BlockPattern::Diagonal);
    detail::require(entries.size() == block.rows, "diagonal Jacobian block of the wrong size");
    for (int i = 0; i < block.rows; ++i) *values_++ = entries[i];
  }

  /// The next block, diagonal with every entry equal to `value`.
  void diagonal(double value) {
    const JacobianBlock& block = next(BlockPattern::Diagonal);
    for (int i = 0; i < block.rows; ++i) *values_++ = value;
  }

  bool finished() const { return next_ == structure_.size(); }

 private:
  const JacobianBlock& next(BlockPattern pattern) {
    detail::require(next_ < structure_.size(), "more Jacobian blocks written than declared");
    const JacobianBlock& block = structure_[next_++];
    detail::require(block.pattern == pattern, "Jacobian block written with the wrong pattern");
    return block;
  }

  std::span<const JacobianBlock> structure_;
  double* values_;
  std::size_t next_ = 0;
};

class HessianWriter {
 public:
  /// `value_index[e]` is the position in `values` of the e-th stored entry of `structure`
  /// (several blocks add to the same entries of the Hessian of the Lagrangian).
  HessianWriter(std::span<const HessianBlock> structure, std::span<const int> value_index,
                double* values)
      : structure_(structure), value_index_(value_index), values_(values) {}

  /// Adds the next block, dense: a matrix over (rows, columns) of the declared block.
  template <typename Derived>
  void dense(const Eigen::MatrixBase<Derived>& matrix) {
    const HessianBlock& block = next(BlockPattern::Dense);
    detail::require(matrix.rows() == block.rows.size && matrix.cols() == block.columns.size,
                    "dense Hessian block of the wrong size");
    for_each_hessian_entry(
        block, [&](int i, int j, int, int) { values_[value_index_[entry_++]] += matrix(i, j); });
  }

  /// Adds the next block, diagonal: its diagonal entries.
  template <typename Derived>
  void diagonal(const Eigen::MatrixBase<Derived>& entries) {
    const HessianBlock& block = next(BlockPattern::Diagonal);
    detail::require(entries.size() == block.rows.size, "diagonal Hessian block of the wrong size");
    for_each_hessian_entry(
        block, [&](int i, int, int, int) { values_[value_index_[entry_++]] += entries[i]; });
  }

  /// Adds the next block, diagonal with every entry equal to `value`.
  void diagonal(double value) {
    const HessianBlock& block = next(BlockPattern::Diagonal);
    for_each_hessian_entry(block,
                           [&](int, int, int, int) { values_[value_index_[entry_++]] += value; });
  }

  bool finished() const { return next_ == structure_.size(); }

 private:
  const HessianBlock& next(BlockPattern pattern) {
    detail::require(next_ < structure_.size(), "more Hessian blocks written than declared");
    const HessianBlock& block = structure_[next_++];
    detail::require(block.pattern == pattern, "Hessian block written with the wrong pattern");
    return block;
  }

  std::span<const HessianBlock> structure_;
  std::span<const int> value_index_;
  double* values_;
  std::size_t next_ = 0;
  std::size_t entry_ = 0;
};

}  // namespace torq
