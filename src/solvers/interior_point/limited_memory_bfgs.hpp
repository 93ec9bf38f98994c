#pragma once
// A limited-memory BFGS approximation of the Hessian of the Lagrangian (internal to the
// interior-point method), as Ipopt's hessian_approximation=limited-memory keeps it
// (Waechter and Biegler, Math. Programming 2006, and Ipopt's options): the last `history`
// pairs of a step s and the change y of the Lagrangian's gradient over it, a pair skipped
// when its curvature s^T y is not sufficiently positive, and the initial matrix sigma I with
// sigma = s^T y / s^T s of the newest pair, clamped to [1e-8, 1e8] (Ipopt's
// limited_memory_initialization scalar1, limited_memory_init_val_min and _max). Kept in the
// compact representation of Byrd, Nocedal and Schnabel (Math. Programming 1994, eq. 2.17):
//
//   B = sigma I - U N^-1 U^T,  U = [sigma S, Y],  N = [ sigma S^T S   L  ]
//                                                      [ L^T          -D  ]
//
// with S, Y the pairs' steps and changes as columns, oldest first, D = diag(s_i^T y_i) and L
// the strictly lower triangle of S^T Y (L_ij = s_i^T y_j, i > j). B is never formed: the
// Newton system factorizes sigma I in its place and adds U by Sherman-Morrison-Woodbury.
#include <Eigen/Eigenvalues>

#include "torq/solvers/kkt/knot_kkt_solver.hpp"
#include "torq/spatial/types.hpp"

namespace torq::detail {

/// The inertia of a symmetric matrix from its eigenvalues: an eigenvalue within
/// `relative_zero` times the largest magnitude counts as zero.
KktInertia eigenvalue_inertia(const Eigen::Ref<const Eigen::VectorXd>& eigenvalues,
                              double relative_zero);

/// The most pairs a limited-memory Hessian holds. The small matrices (2k x 2k) have this
/// bound in their type, so that Eigen keeps them and its decompositions' work space in
/// place whatever k is (a dynamic size would allocate a work vector in every
/// eigen-decomposition, and on every change of k).
constexpr int kMostLimitedMemoryPairs = 32;
using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor,
                                  2 * kMostLimitedMemoryPairs, 2 * kMostLimitedMemoryPairs>;
using SmallVector =
    Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, 2 * kMostLimitedMemoryPairs, 1>;

class LimitedMemoryBfgs {
 public:
  /// All storage is allocated here; updates and products allocate nothing. `history`: 1 to
  /// kMostLimitedMemoryPairs.
  LimitedMemoryBfgs(int dimension, int history);

  int dimension() const { return static_cast<int>(steps_.rows()); }
  int history() const { return static_cast<int>(steps_.cols()); }
  /// The number of pairs held (k <= history): U has 2k columns.
  int size() const { return size_; }
  double sigma() const { return sigma_; }

  /// Adds the pair of a step and the change of the Lagrangian's gradient over it, dropping
  /// the oldest when the memory is full, unless s^T y <= sqrt(eps) |s| |y| (the update would
  /// not keep B positive definite, or be dominated by round-off); returns whether it was
  /// added. After more than two skips in a row the memory is cleared (Ipopt's
  /// limited_memory_max_skipping), since the pairs no longer describe the curvature here.
  bool update(const VectorX<double>& step, const VectorX<double>& gradient_change);
  /// Forgets every pair: B = I again.
  void clear();

  /// U (dimension x 2k) and N (2k x 2k) of the compact representation.
  auto columns() const { return columns_.leftCols(2 * size_); }
  auto middle() const { return middle_.topLeftCorner(2 * size_, 2 * size_); }
  /// The inertia of N: (k, k, 0) while the steps are linearly independent (sigma S^T S is
  /// positive definite, and so is D, so the Schur complement -D - L^T (sigma S^T S)^-1 L is
  /// negative definite).
  KktInertia middle_inertia() const;
  /// out += (B - sigma I) v = -U N^-1 U^T v.
  void add_low_rank_product(const double* v, double* out) const;
  /// B as a dense matrix (for tests: dimension^2 storage).
  MatrixX<double> dense() const;

 private:
  /// Forgets the oldest pair (without rebuilding U and N).
  void drop_oldest();
  void rebuild();

  int size_ = 0, skipped_ = 0;
  double sigma_ = 1;
  MatrixX<double> steps_, changes_;  // S and Y, oldest pair first
  MatrixX<double> columns_;
  SmallMatrix middle_;
  Eigen::SelfAdjointEigenSolver<SmallMatrix> middle_eigen_;  // of N
  mutable SmallVector small_, small_product_;
};

}  // namespace torq::detail
