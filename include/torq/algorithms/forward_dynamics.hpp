#pragma once
// Forward dynamics by the articulated-body algorithm (Featherstone 2008, table 7.1), with
// contact forces: solves M(q) vdot + h(q, v) = tau + sum_i J_i(q)^T lambda_i for vdot.
#include <Eigen/Cholesky>

#include "torq/algorithms/contact.hpp"
#include "torq/algorithms/detail/joint_motion.hpp"

namespace torq {

/// Accelerations (nv) under generalized forces tau (nv; zero on the floating base for a
/// free-floating robot) and contact forces lambda. Result in data.ddq.
template <typename S>
const VectorX<S>& forward_dynamics(const Model<S>& model, Data<S>& data, const ConstVectorRef<S>& q,
                                   const ConstVectorRef<S>& v, const ConstVectorRef<S>& tau,
                                   ContactList contacts, const ConstVectorRef<S>& lambda) {
  check_size(tau.size(), model.nv, "tau (generalized forces)");
  detail::propagate_kinematics(model, data, q, v);
  if (!contacts.empty()) set_contact_wrenches(model, data, contacts, lambda);
  const int nb = model.num_bodies();
  for (int i = 1; i < nb; ++i) {
    const Inertia<S>& I = model.inertias[i];
    data.articulated_inertia[i] = I.matrix();
    data.articulated_bias[i] = data.v[i].cross(I * data.v[i]);
    if (!contacts.empty()) data.articulated_bias[i] -= data.f_ext[i];
  }

  // Backward sweep: articulated inertias and bias forces of the subtrees.
  Matrix6<S> base_U, base_D;
  Vector6<S> base_u;
  for (int i = nb - 1; i >= 1; --i) {
    const Matrix6<S>& IA = data.articulated_inertia[i];
    const Force<S>& pA = data.articulated_bias[i];
    const int iv = model.idx_v[i];
    if (model.joint_types[i] == JointType::FloatingBaseMRP) {
      // The floating base is the root: nothing to pass on, keep its 6x6 blocks.
      const Matrix6<S> Sm = detail::floating_base_subspace(data.oMi[i].rotation);
      base_U = IA * Sm;
      base_D = Sm.transpose() * base_U;
      base_u =
          tau.template segment<6>(iv) - detail::floating_base_project(data.oMi[i].rotation, pA);
      continue;
    }
    const Vector3<S>& axis = model.joint_axes[i];
    Vector6<S>& U = data.U[i];
    if (model.joint_types[i] == JointType::Revolute)
      U.noalias() = IA.template rightCols<3>() * axis;
    else
      U.noalias() = IA.template leftCols<3>() * axis;
    const S D = model.joint_types[i] == JointType::Revolute ? axis.dot(U.template tail<3>())
                                                            : axis.dot(U.template head<3>());
    data.D_inv[i] = S(1) / D;
    data.u[i] = tau[iv] - detail::one_dof_project(model.joint_types[i], axis, pA);
    const int p = model.parents[i];
    if (p > 0) {
      const Matrix6<S> Ia = IA - data.D_inv[i] * U * U.transpose();
      const Vector6<S> pa = pA.vector() + Ia * data.c[i].vector() + U * (data.D_inv[i] * data.u[i]);
      data.articulated_inertia[p] += transform_inertia_matrix(data.liMi[i], Ia);
      data.articulated_bias[p] += data.liMi[i].act(Force<S>::FromVector(pa));
    }
  }

  // Forward sweep: accelerations.
  const Motion<S> world_acceleration = -model.gravity;
  for (int i = 1; i < nb; ++i) {
    const int p = model.parents[i];
    const int iv = model.idx_v[i];
    const Motion<S>& parent_acceleration = p > 0 ? data.a[p] : world_acceleration;
    const Vector6<S> a = (data.liMi[i].act_inverse(parent_acceleration) + data.c[i]).vector();
    if (model.joint_types[i] == JointType::FloatingBaseMRP) {
      const Vector6<S> ddq_base = base_D.llt().solve(base_u - base_U.transpose() * a);
      data.ddq.template segment<6>(iv) = ddq_base;
      data.a[i] = Motion<S>::FromVector(a + detail::floating_base_subspace(data.oMi[i].rotation) *
                                                ddq_base);
    } else {
      const S ddq = data.D_inv[i] * (data.u[i] - data.U[i].dot(a));
      data.ddq[iv] = ddq;
      data.a[i] = Motion<S>::FromVector(a) +
                  one_dof_motion_subspace(model.joint_types[i], model.joint_axes[i]) * ddq;
    }
  }
  return data.ddq;
}

/// Forward dynamics without contact forces.
template <typename S>
const VectorX<S>& forward_dynamics(const Model<S>& model, Data<S>& data, const ConstVectorRef<S>& q,
                                   const ConstVectorRef<S>& v, const ConstVectorRef<S>& tau) {
  return forward_dynamics(model, data, q, v, tau, ContactList{}, VectorX<S>());
}

extern template const VectorX<double>& forward_dynamics<double>(const Model<double>&, Data<double>&,
                                                                const ConstVectorRef<double>&,
                                                                const ConstVectorRef<double>&,
                                                                const ConstVectorRef<double>&,
                                                                ContactList,
                                                                const ConstVectorRef<double>&);
extern template const VectorX<double>& forward_dynamics<double>(const Model<double>&, Data<double>&,
                                                                const ConstVectorRef<double>&,
                                                                const ConstVectorRef<double>&,
                                                                const ConstVectorRef<double>&);

}  // namespace torq
