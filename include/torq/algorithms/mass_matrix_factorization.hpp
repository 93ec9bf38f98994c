#pragma once
// The tree-sparse factorization M = L^T L of the mass matrix (Featherstone, "Rigid Body
// Dynamics Algorithms", 2008, sec. 6.5). L has nonzeros only where a coordinate supports
// another, so factorizing and solving cost O(nv d^2) and O(nv d) per right-hand side, d the
// depth of the tree, instead of O(nv^3) and O(nv^2) for a dense Cholesky.
#include <algorithm>
#include <array>
#include <type_traits>
#include <utility>

#include "torq/algorithms/check.hpp"
#include "torq/algorithms/detail/joint_motion.hpp"

namespace torq {

/// Factorizes data.mass_matrix (call mass_matrix or inverse_dynamics_derivatives first)
/// into data.mass_matrix_ltl; data.mass_matrix is left unchanged and only its upper
/// triangle is read (MassMatrixTriangles::Upper suffices).
template <typename S>
void factorize_mass_matrix(const Model<S>& model, Data<S>& data) {
  using std::sqrt;
  MatrixX<S>& H = data.mass_matrix_ltl;
  const std::vector<int>& parent = data.dof_parent;
  // Only the entries of L's pattern are read and written: M_ik, i = k or an ancestor of k.
  for (int k = 0; k < model.nv; ++k)
    for (int i = k; i >= 0; i = parent[i]) H(k, i) = data.mass_matrix(i, k);
  for (int k = model.nv - 1; k >= 0; --k) {
    H(k, k) = sqrt(H(k, k));
    // One division: a division per entry would sit in the chain of dependent updates.
    const S inverse_diagonal = S(1) / H(k, k);
    for (int i = parent[k]; i >= 0; i = parent[i]) H(k, i) *= inverse_diagonal;
    for (int i = parent[k]; i >= 0; i = parent[i])
      for (int j = i; j >= 0; j = parent[j]) H(i, j) -= H(k, i) * H(k, j);
  }
}

/// Overwrites each column b of X with M^-1 b, using the factor of factorize_mass_matrix.
template <typename S, typename Derived>
void solve_with_mass_matrix(const Model<S>& model, const Data<S>& data,
                            const Eigen::MatrixBase<Derived>& X_inout) {
  auto& X = const_cast<Eigen::MatrixBase<Derived>&>(X_inout);
  const MatrixX<S>& L = data.mass_matrix_ltl;
  const std::vector<int>& parent = data.dof_parent;
  for (Eigen::Index c = 0; c < X.cols(); ++c) {
    auto x = X.col(c);
    for (int i = model.nv - 1; i >= 0; --i) {  // L^T y = b
      x[i] /= L(i, i);
      for (int j = parent[i]; j >= 0; j = parent[j]) x[j] -= L(i, j) * x[i];
    }
    for (int i = 0; i < model.nv; ++i) {  // L x = y
      for (int j = parent[i]; j >= 0; j = parent[j]) x[i] -= L(i, j) * x[j];
      x[i] /= L(i, i);
    }
  }
}

namespace detail {

/// Up to kCapacity ancestors j of a coordinate i with their factor entries L(i, j), read off
/// the parent chain once so that the updates that use them do not wait on it.
template <typename S>
struct AncestorBatch {
  static constexpr int kCapacity = 16;
  std::array<int, kCapacity> index;
  std::array<S, kCapacity> factor;
  int count = 0;
};

/// Rows a step of solve_transposed_with_mass_matrix handles at once: blocks of up to four
/// chunks (their sums are independent, so they overlap), a chunk being one register of
/// doubles. Without AVX-512 a chunk of eight rows would be two AVX2 registers, and the
/// rows past a multiple of eight (or all of them, below eight) cost a whole masked chunk.
#ifdef __AVX512F__
constexpr int kSolveChunk = 8;
#else
constexpr int kSolveChunk = 4;
#endif
template <typename S, int Rows = kSolveChunk>
using SolveBlock = Eigen::Matrix<S, Rows, 1>;

/// Calls block.template operator()<Rows>(r, masked) for blocks of rows covering [0, end),
/// end <= the number of rows: blocks of 4, 2 and 1 chunks, then (when end is not a multiple
/// of a chunk) the last chunk of rows before end with `masked` set, its rows already
/// covered to be masked out by the caller (tail_mask). With fewer rows than a chunk it
/// returns false and does nothing.
template <typename Block>
bool for_each_block(Eigen::Index end, const Block& block) {
  if (end < kSolveChunk) return false;
  Eigen::Index r = 0;
  for (; r + 4 * kSolveChunk <= end; r += 4 * kSolveChunk)
    block.template operator()<4 * kSolveChunk>(r, false);
  if (r + 2 * kSolveChunk <= end) {
    block.template operator()<2 * kSolveChunk>(r, false);
    r += 2 * kSolveChunk;
  }
  if (r + kSolveChunk <= end) {
    block.template operator()<kSolveChunk>(r, false);
    r += kSolveChunk;
  }
  if (r < end) block.template operator()<kSolveChunk>(end - kSolveChunk, true);
  return true;
}

/// 1 for the rows of the last chunk before `end` that no whole chunk covers, 0 for the others.
template <typename S>
SolveBlock<S> tail_mask(Eigen::Index end) {
  SolveBlock<S> mask;
  const Eigen::Index covered = end / kSolveChunk * kSolveChunk;
  for (int k = 0; k < kSolveChunk; ++k) mask[k] = end - kSolveChunk + k >= covered ? S(1) : S(0);
  return mask;
}

/// First half, one batch of ancestors of i: X_j -= L_ij X_i over rows [begin, end), begin a
/// multiple of a chunk (so that the masked chunk of for_each_block is the one before end).
template <typename S>
void subtract_from_ancestors(const AncestorBatch<S>& batch, MatrixX<S>& X, int i,
                             Eigen::Index begin, Eigen::Index end, const SolveBlock<S>& mask) {
  const S* xi = X.col(i).data() + begin;
  const bool blocked = for_each_block(end - begin, [&]<int Rows>(Eigen::Index r, bool masked) {
    SolveBlock<S, Rows> x = Eigen::Map<const SolveBlock<S, Rows>>(xi + r);
    if constexpr (Rows == kSolveChunk)
      if (masked) x = x.cwiseProduct(mask);
    for (int k = 0; k < batch.count; ++k)
      Eigen::Map<SolveBlock<S, Rows>>(X.col(batch.index[k]).data() + begin + r) -=
          batch.factor[k] * x;
  });
  if (!blocked)
    for (Eigen::Index r = 0; r < end - begin; ++r)
      for (int k = 0; k < batch.count; ++k) X(begin + r, batch.index[k]) -= batch.factor[k] * xi[r];
}

/// Second half, one batch of ancestors of i: X_i -= sum over the batch of L_ij X_j.
template <typename S>
void subtract_ancestors(const AncestorBatch<S>& batch, MatrixX<S>& X, int i,
                        const SolveBlock<S>& mask) {
  S* xi = X.col(i).data();
  const Eigen::Index n = X.rows();
  const bool blocked = for_each_block(n, [&]<int Rows>(Eigen::Index r, bool masked) {
    using Block = SolveBlock<S, Rows>;
    Block sum = batch.factor[0] * Eigen::Map<const Block>(X.col(batch.index[0]).data() + r);
    for (int k = 1; k < batch.count; ++k)
      sum += batch.factor[k] * Eigen::Map<const Block>(X.col(batch.index[k]).data() + r);
    if constexpr (Rows == kSolveChunk)
      if (masked) sum = sum.cwiseProduct(mask);
    Eigen::Map<Block>(xi + r) -= sum;
  });
  if (!blocked)
    for (Eigen::Index r = 0; r < n; ++r)
      for (int k = 0; k < batch.count; ++k) xi[r] -= batch.factor[k] * X(r, batch.index[k]);
}

/// Calls apply(batch) for the ancestors of i, in batches.
template <typename S, typename Apply>
void for_each_ancestor_batch(const Data<S>& data, int i, const Apply& apply) {
  const std::vector<int>& parent = data.dof_parent;
  AncestorBatch<S> batch;
  for (int j = parent[i]; j >= 0;) {
    batch.count = 0;
    for (; j >= 0 && batch.count < AncestorBatch<S>::kCapacity; j = parent[j]) {
      batch.index[batch.count] = j;
      batch.factor[batch.count] = data.mass_matrix_ltl(i, j);
      ++batch.count;
    }
    apply(batch);
  }
}

}  // namespace detail

/// Which entries of the right-hand sides of solve_transposed_with_mass_matrix may be nonzero.
enum class RightHandSides {
  Dense,
  /// Xt(r, i) = 0 for every r past the subtree of coordinate i, as in dID/dq^T, dID/dv^T
  /// (an entry couples two coordinates on one branch of the tree) and the identity: the
  /// first half of the solve then skips those rows.
  WithinSubtree,
  /// The identity, for M^-1. In the first half X_i stays zero outside the subtree of i,
  /// rows [i, end of the subtree) (the descendants that update it are zero there too), so
  /// the first half also skips the rows before i's chunk.
  Identity,
};

namespace detail {

/// The rows [begin, end) of X_i that the first half of solve_transposed_with_mass_matrix
/// updates, in whole chunks where possible: rows outside them are zero in X_i.
template <typename S>
std::pair<Eigen::Index, Eigen::Index> first_half_rows(const Model<S>& model, const Data<S>& data,
                                                      RightHandSides structure, int i) {
  const Eigen::Index n = model.nv;
  if (structure == RightHandSides::Dense) return {0, n};
  const Eigen::Index chunks =
      (detail::dof_subtree_end(model, data, i) + kSolveChunk - 1) / kSolveChunk;
  const Eigen::Index end = std::min(n, chunks * kSolveChunk);
  if (structure == RightHandSides::WithinSubtree) return {0, end};
  return {i / kSolveChunk * kSolveChunk, end};
}

}  // namespace detail

/// Overwrites each row b^T of every matrix Xt (each nv x nv) with b^T M^-1 = (M^-1 b)^T,
/// using the factor of factorize_mass_matrix. The same steps as solve_with_mass_matrix, but
/// each step updates a whole column of Xt (one entry of every right-hand side at once), in
/// chunks of rows held in registers: the work vectorizes and is not a chain of dependent
/// scalar updates, as a column-by-column solve is. Several matrices in one call share the
/// walk over the tree; structures[k] is the structure of the k-th matrix.
template <typename S, typename... Matrices>
void solve_transposed_with_mass_matrix(
    const Model<S>& model, const Data<S>& data,
    const std::array<RightHandSides, sizeof...(Matrices)>& structures, Matrices&... Xt) {
  static_assert((std::is_same_v<Matrices, MatrixX<S>> && ...), "plain nv x nv matrices");
  using detail::kSolveChunk;
  const MatrixX<S>& L = data.mass_matrix_ltl;
  const Eigen::Index n = model.nv;
  ((check_size(Xt.rows(), model.nv, "transposed right-hand sides"),
    check_size(Xt.cols(), model.nv, "transposed right-hand sides")),
   ...);
  const detail::SolveBlock<S> mask = detail::tail_mask<S>(n);
  constexpr std::size_t count = sizeof...(Matrices);
  for (int i = model.nv - 1; i >= 0; --i) {  // y^T L = b^T
    std::array<std::pair<Eigen::Index, Eigen::Index>, count> rows;
    for (std::size_t k = 0; k < count; ++k)
      rows[k] = detail::first_half_rows(model, data, structures[k], i);
    const S inverse_diagonal = S(1) / L(i, i);
    std::size_t k = 0;
    ((Xt.col(i).segment(rows[k].first, rows[k].second - rows[k].first) *= inverse_diagonal, ++k),
     ...);
    detail::for_each_ancestor_batch(data, i, [&](const detail::AncestorBatch<S>& batch) {
      std::size_t m = 0;
      ((detail::subtract_from_ancestors(batch, Xt, i, rows[m].first, rows[m].second, mask), ++m),
       ...);
    });
  }
  for (int i = 0; i < model.nv; ++i) {  // x^T L^T = y^T
    detail::for_each_ancestor_batch(data, i, [&](const detail::AncestorBatch<S>& batch) {
      (detail::subtract_ancestors(batch, Xt, i, mask), ...);
    });
    const S inverse_diagonal = S(1) / L(i, i);
    ((Xt.col(i) *= inverse_diagonal), ...);
  }
}

/// solve_transposed_with_mass_matrix with one structure for every matrix.
template <typename S, typename... Matrices>
void solve_transposed_with_mass_matrix(const Model<S>& model, const Data<S>& data,
                                       RightHandSides structure, Matrices&... Xt) {
  std::array<RightHandSides, sizeof...(Matrices)> structures;
  structures.fill(structure);
  solve_transposed_with_mass_matrix(model, data, structures, Xt...);
}

}  // namespace torq
