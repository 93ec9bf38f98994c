#pragma once
// A Householder QR factorization in place, with optional column pivoting that stops at the
// numerical rank, for the knot-structured KKT solver. Eigen's decompositions own their
// storage and reallocate when a stage's row count changes between factorizations (the rank
// of the rows deferred to a stage is a numerical fact); this one works on views of buffers
// sized once, so a factorization allocates nothing.
#include <Eigen/Core>

namespace torq::detail {

using MatrixRef = Eigen::Ref<Eigen::MatrixXd>;
/// Up to this many columns, a reflector acts on a block column by column (apply_reflector).
constexpr Eigen::Index kFewColumns = 4;

/// Factorizes A (m x n) as Q R with A's columns permuted by `permutation` (when pivoting:
/// the column of largest remaining norm first). On return the upper triangle of A holds R,
/// the part below the diagonal the Householder vectors (unit first entry implied) and
/// tau[0..rank) their factors. With pivoting, stops when the largest remaining column norm
/// is at most `tolerance` (or zero) and returns the rank; without, factorizes min(m, n)
/// columns. `norms` has room for n entries.
int householder_qr(MatrixRef a, double* tau, int* permutation, double* norms, bool pivoting,
                   double tolerance);

/// B <- H_k B for one Householder reflector H_k = I - tau v v^T, v = [1; a(k+1:, k)], acting
/// on rows k.. of B: one matrix-vector product and one rank-1 update, or for a vector B or
/// one of up to kFewColumns columns (the solves') a dot product and an update per column;
/// nothing where tau = 0 (H_k = I).
template <typename Derived>
void apply_reflector(const MatrixRef& a, double tau, int k, Eigen::MatrixBase<Derived>& b,
                     double* work) {
  if (tau == 0) return;
  const int m = static_cast<int>(a.rows());
  const auto v_tail = a.col(k).tail(m - k - 1);
  // Eigen's general matrix-vector product costs more than the arithmetic at these sizes, for
  // a vector and for the few columns of a solve with several right-hand sides.
  const auto reflect_column = [&](auto&& column) {
    auto tail = column.tail(m - k - 1);
    const double w = tau * (column[k] + v_tail.dot(tail));
    column[k] -= w;
    tail -= w * v_tail;
  };
  if constexpr (Derived::ColsAtCompileTime == 1) {
    reflect_column(b);
    return;
  } else if (b.cols() <= kFewColumns) {
    for (Eigen::Index c = 0; c < b.cols(); ++c) reflect_column(b.col(c));
    return;
  }
  Eigen::Map<Eigen::RowVectorXd> w(work, b.cols());
  w = b.row(k);
  w.noalias() += v_tail.transpose() * b.bottomRows(m - k - 1);
  w *= tau;
  b.row(k) -= w;
  b.bottomRows(m - k - 1).noalias() -= v_tail * w;
}

/// B <- Q^T B with the first `reflectors` Householder vectors of a factorized A. `work` has
/// room for B's columns.
template <typename Derived>
void apply_qr_transpose(const MatrixRef& a, const double* tau, int reflectors,
                        Eigen::MatrixBase<Derived>& b, double* work) {
  for (int k = 0; k < reflectors; ++k) apply_reflector(a, tau[k], k, b, work);
}

/// B <- Q B with the first `reflectors` Householder vectors of a factorized A.
template <typename Derived>
void apply_qr(const MatrixRef& a, const double* tau, int reflectors, Eigen::MatrixBase<Derived>& b,
              double* work) {
  for (int k = reflectors - 1; k >= 0; --k) apply_reflector(a, tau[k], k, b, work);
}

}  // namespace torq::detail
