#pragma once
// A Householder QR factorization in place, with optional column pivoting that stops at the
// numerical rank, for the knot-structured KKT solver. Eigen's decompositions own their
// storage and reallocate when a stage's row count changes between factorizations (the rank
// of the rows deferred to a stage is a numerical fact); this one works on views of buffers
// sized once, so a factorization allocates nothing.
#include <Eigen/Core>

namespace torq::detail {

using MatrixRef = Eigen::Ref<Eigen::MatrixXd>;

/// Factorizes A (m x n) as Q R with A's columns permuted by `permutation` (when pivoting:
/// the column of largest remaining norm first). On return the upper triangle of A holds R,
/// the part below the diagonal the Householder vectors (unit first entry implied) and
/// tau[0..rank) their factors. With pivoting, stops when the largest remaining column norm
/// is at most `tolerance` (or zero) and returns the rank; without, factorizes min(m, n)
/// columns. `norms` has room for n entries.
int householder_qr(MatrixRef a, double* tau, int* permutation, double* norms, bool pivoting,
                   double tolerance);

/// B <- Q^T B with the first `reflectors` Householder vectors of a factorized A.
template <typename Derived>
void apply_qr_transpose(const MatrixRef& a, const double* tau, int reflectors,
                        Eigen::MatrixBase<Derived>& b) {
  const int m = static_cast<int>(a.rows());
  for (int k = 0; k < reflectors; ++k) {
    const int length = m - k;
    if (length <= 1 && tau[k] == 0) continue;
    auto v_tail = a.col(k).tail(length - 1);
    for (int j = 0; j < b.cols(); ++j) {
      double dot = b(k, j) + v_tail.dot(b.col(j).tail(length - 1));
      dot *= tau[k];
      b(k, j) -= dot;
      b.col(j).tail(length - 1) -= dot * v_tail;
    }
  }
}

/// B <- Q B with the first `reflectors` Householder vectors of a factorized A.
template <typename Derived>
void apply_qr(const MatrixRef& a, const double* tau, int reflectors,
              Eigen::MatrixBase<Derived>& b) {
  const int m = static_cast<int>(a.rows());
  for (int k = reflectors - 1; k >= 0; --k) {
    const int length = m - k;
    auto v_tail = a.col(k).tail(length - 1);
    for (int j = 0; j < b.cols(); ++j) {
      double dot = b(k, j) + v_tail.dot(b.col(j).tail(length - 1));
      dot *= tau[k];
      b(k, j) -= dot;
      b.col(j).tail(length - 1) -= dot * v_tail;
    }
  }
}

}  // namespace torq::detail
