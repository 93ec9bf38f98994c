#pragma once
// Most blocks compute their Hessian contribution as one dense symmetric matrix over a few
// variable blocks (their "local variables", concatenated), of which only some pairs of
// blocks are nonzero by the formulation. LocalHessian declares those pairs once and writes
// them from the local matrix in the same order.
#include <utility>
#include <vector>

#include "torq/transcription/block_writers.hpp"

namespace torq {

class LocalHessian {
 public:
  explicit LocalHessian(std::vector<VariableBlock> variables);

  /// Declares the block pair (variables[i], variables[j]) structurally nonzero; i == j is the
  /// diagonal block of variables[i]. Pairs with an empty variable block are ignored.
  void add_pair(int i, int j);
  /// Declares every pair nonzero.
  void add_all_pairs();

  /// Size of the local matrix (the summed sizes of the local variables).
  int size() const { return size_; }
  /// Row (and column) of variables[i] in the local matrix.
  int offset(int i) const { return offsets_[i]; }

  std::vector<HessianBlock> structure() const;
  /// Writes the declared pairs of the symmetric `local` matrix (size() x size()).
  void write(const Eigen::Ref<const MatrixX<double>>& local, HessianWriter& out) const;

 private:
  std::vector<VariableBlock> variables_;
  std::vector<int> offsets_;
  std::vector<std::pair<int, int>> pairs_;
  int size_ = 0;
};

}  // namespace torq
