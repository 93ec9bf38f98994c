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

  // Projects a force at body j onto the velocity coordinates of joint j.
  auto project = [&](int j, const Force<S>& F) -> Vector6<S> {
    Vector6<S> out = Vector6<S>::Zero();
    if (model.joint_types[j] == JointType::FloatingBaseMRP)
      out = detail::floating_base_project(data.oMi[j].rotation, F);
    else
      out[0] = detail::one_dof_project(model.joint_types[j], model.joint_axes[j], F);
    return out;
  };

  for (int i = nb - 1; i >= 1; --i) {
    const Inertia<S>& Ic = data.composite_inertia[i];
    const int iv = model.idx_v[i];
    if (model.joint_types[i] == JointType::FloatingBaseMRP) {
      // The base is the root: its column block is only the diagonal S^T Ic S.
      const Matrix6<S> Sm = detail::floating_base_subspace(data.oMi[i].rotation);
      M.template block<6, 6>(iv, iv) = Sm.transpose() * Ic.matrix() * Sm;
    } else {
      Force<S> F = Ic * one_dof_motion_subspace(model.joint_types[i], model.joint_axes[i]);
      M(iv, iv) = project(i, F)[0];
      for (int j = i; model.parents[j] > 0;) {
        F = data.liMi[j].act(F);
        j = model.parents[j];
        const int jv = model.idx_v[j];
        const Vector6<S> column = project(j, F);
        const int nvj = joint_nv(model.joint_types[j]);
        M.block(jv, iv, nvj, 1) = column.head(nvj);
        M.block(iv, jv, 1, nvj) = column.head(nvj).transpose();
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
