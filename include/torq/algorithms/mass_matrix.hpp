#pragma once
// The joint-space mass matrix by the composite-rigid-body algorithm (Featherstone 2008,
// table 6.2), in world coordinates: with every body's inertia and joint motion columns in
// the world frame, a subtree's composite inertia is a plain sum (no transform per level)
// and an entry M_ij = S_i . (I_c S_j) is one 6-vector dot product, so no force has to be
// carried up the tree joint by joint.
#include "torq/algorithms/jacobian.hpp"

namespace torq {

/// Which triangles of M a mass-matrix routine fills.
enum class MassMatrixTriangles {
  /// M_ij for i <= j only (what the tree-sparse factorization reads); the strict lower
  /// triangle is left as it was.
  Upper,
  Both,
};

namespace detail {

/// Body k's world inertia (data.composite_inertia[k], before the subtree sums) and world
/// joint columns, from data.oMi[k].
template <typename S>
void set_world_body_terms(const Model<S>& model, Data<S>& data, int k) {
  data.composite_inertia[k].set_expressed_in(data.oMi[k], model.inertias[k]);
  joint_jacobian_columns(model, data, k);
}

/// The backward sweep: composite inertias, leaves first, and the entries of M.
template <typename S>
void accumulate_mass_matrix(const Model<S>& model, Data<S>& data, MassMatrixTriangles triangles) {
  std::vector<InertialParameters<S>>& Ic = data.composite_inertia;
  const Matrix6X<S>& Sw = data.joint_jacobian_world;
  MatrixX<S>& M = data.mass_matrix;
  const bool both = triangles == MassMatrixTriangles::Both;
  // When body k is reached, Ic[k] holds its whole subtree.
  for (int k = model.num_bodies() - 1; k >= 1; --k) {
    const int first = model.idx_v[k];
    for (int j = first + joint_nv(model.joint_types[k]) - 1; j >= first; --j) {
      const Force<S> F =
          Ic[k] * Motion<S>(Sw.col(j).template head<3>(), Sw.col(j).template tail<3>());
      // S_i . F by its halves: F stays in registers (a 6-vector assembled from two halves
      // goes through memory, and its reload waits for the stores).
      const auto entry_of = [&](int i) {
        return Sw.col(i).template head<3>().dot(F.linear) +
               Sw.col(i).template tail<3>().dot(F.angular);
      };
      // The coordinates that support j (its own joint's earlier ones, then the ancestors').
      M(j, j) = entry_of(j);
      for (int i = data.dof_parent[j]; i >= 0; i = data.dof_parent[i]) {
        const S entry = entry_of(i);
        M(i, j) = entry;
        if (both) M(j, i) = entry;
      }
    }
    const int p = model.parents[k];
    if (p > 0) Ic[p] += Ic[k];
  }
}

}  // namespace detail

/// M(q) from the placements already in data (data.oMi: forward_kinematics, or the
/// kinematics sweep of inverse or forward dynamics): the composite-inertia pass alone.
/// Leaves the world joint columns in data.joint_jacobian_world and the world composite
/// inertias in data.composite_inertia. Entries that couple coordinates on different
/// branches of the tree are zero and never written. Result in data.mass_matrix.
template <typename S>
const MatrixX<S>& mass_matrix_from_kinematics(const Model<S>& model, Data<S>& data,
                                              MassMatrixTriangles triangles) {
  for (int k = 1; k < model.num_bodies(); ++k) detail::set_world_body_terms(model, data, k);
  detail::accumulate_mass_matrix(model, data, triangles);
  return data.mass_matrix;
}

/// M(q), symmetric; both triangles filled unless asked otherwise. Result in
/// data.mass_matrix.
template <typename S>
const MatrixX<S>& mass_matrix(const Model<S>& model, Data<S>& data, const ConstVectorRef<S>& q,
                              MassMatrixTriangles triangles = MassMatrixTriangles::Both) {
  // (Forward kinematics fused into the sweep of the world terms measured slower.)
  forward_kinematics(model, data, q);
  return mass_matrix_from_kinematics(model, data, triangles);
}

extern template const MatrixX<double>& mass_matrix_from_kinematics<double>(const Model<double>&,
                                                                           Data<double>&,
                                                                           MassMatrixTriangles);
extern template const MatrixX<double>& mass_matrix<double>(const Model<double>&, Data<double>&,
                                                           const ConstVectorRef<double>&,
                                                           MassMatrixTriangles);

}  // namespace torq
