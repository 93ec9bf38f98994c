#pragma once
// The joint-space mass matrix by the composite-rigid-body algorithm (Featherstone 2008,
// table 6.2).
#include "torq/algorithms/detail/joint_motion.hpp"

namespace torq {

/// M(q), symmetric, both triangles filled. Result in data.mass_matrix.
template <typename S>
const MatrixX<S>& mass_matrix(const Model<S>& model, Data<S>& data, const ConstVectorRef<S>& q) {
  forward_kinematics(model, data, q);
  const int nb = model.num_bodies();
  for (int i = 1; i < nb; ++i) data.composite_inertia[i] = model.inertias[i];
  MatrixX<S>& M = data.mass_matrix;

  for (int i = nb - 1; i >= 1; --i) {
    const Inertia<S>& Ic = data.composite_inertia[i];
    const int iv = model.idx_v[i];
    if (model.joint_types[i] == JointType::FloatingBaseMRP) {
      // The base is the root: its column block is only the diagonal S^T Ic S.
      const Matrix6<S> Sm = detail::floating_base_subspace(data.oMi[i].rotation);
      M.template block<6, 6>(iv, iv) = Sm.transpose() * Ic.matrix() * Sm;
    } else {
      Force<S> F = Ic * one_dof_motion_subspace(model.joint_types[i], model.joint_axes[i]);
      M(iv, iv) = detail::one_dof_project(model.joint_types[i], model.joint_axes[i], F);
      for (int j = i; model.parents[j] > 0;) {
        F = data.liMi[j].act(F);
        j = model.parents[j];
        const int jv = model.idx_v[j];
        if (model.joint_types[j] == JointType::FloatingBaseMRP) {
          const Vector6<S> column = detail::floating_base_project(data.oMi[j].rotation, F);
          M.template block<6, 1>(jv, iv) = column;
          M.template block<1, 6>(iv, jv) = column.transpose();
        } else {
          M(jv, iv) = M(iv, jv) = detail::one_dof_project(model.joint_types[j], model.joint_axes[j], F);
        }
      }
    }
    const int p = model.parents[i];
    if (p > 0) data.composite_inertia[p] += Ic.transformed_by(data.liMi[i]);
  }
  return M;
}

extern template const MatrixX<double>& mass_matrix<double>(const Model<double>&, Data<double>&,
                                                           const ConstVectorRef<double>&);

}  // namespace torq
