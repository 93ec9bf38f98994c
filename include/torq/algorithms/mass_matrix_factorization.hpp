#pragma once
// The tree-sparse factorization M = L^T L of the mass matrix (Featherstone, "Rigid Body
// Dynamics Algorithms", 2008, sec. 6.5). L has nonzeros only where a coordinate supports
// another, so factorizing and solving cost O(nv d^2) and O(nv d) per right-hand side, d the
// depth of the tree, instead of O(nv^3) and O(nv^2) for a dense Cholesky.
#include "torq/model/data.hpp"

namespace torq {

/// Factorizes data.mass_matrix (call mass_matrix or inverse_dynamics_derivatives first)
/// into data.mass_matrix_ltl; data.mass_matrix is left unchanged.
template <typename S>
void factorize_mass_matrix(const Model<S>& model, Data<S>& data) {
  using std::sqrt;
  MatrixX<S>& H = data.mass_matrix_ltl;
  H = data.mass_matrix;
  const std::vector<int>& parent = data.dof_parent;
  for (int k = model.nv - 1; k >= 0; --k) {
    H(k, k) = sqrt(H(k, k));
    for (int i = parent[k]; i >= 0; i = parent[i]) H(k, i) /= H(k, k);
    for (int i = parent[k]; i >= 0; i = parent[i])
      for (int j = i; j >= 0; j = parent[j]) H(i, j) -= H(k, i) * H(k, j);
  }
}

/// Overwrites each column b of X with M^-1 b, using the factor of factorize_mass_matrix.
template <typename S, typename Derived>
void solve_with_mass_matrix(const Model<S>& model, const Data<S>& data, const Eigen::MatrixBase<Derived>& X_inout) {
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

}  // namespace torq
