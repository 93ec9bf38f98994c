#pragma once
// Inverse dynamics by the recursive Newton-Euler algorithm (Featherstone, "Rigid Body
// Dynamics Algorithms", 2008, table 5.1), with contact forces:
//   tau = M(q) a + h(q, v) - sum_i J_i(q)^T lambda_i   (FORMULATION.md, paper eq. 3).
// Gravity enters as an upward acceleration of the world.
#include "torq/algorithms/contact.hpp"
#include "torq/algorithms/detail/joint_motion.hpp"

namespace torq {

/// Backward sweep shared by the inverse-dynamics variants: data.f (already holding the body
/// forces) is accumulated towards the root and projected on the joints into data.tau.
template <typename S>
void accumulate_joint_forces(const Model<S>& model, Data<S>& data) {
  for (int i = model.num_bodies() - 1; i >= 1; --i) {
    const int iv = model.idx_v[i];
    if (model.joint_types[i] == JointType::FloatingBaseMRP)
      data.tau.template segment<6>(iv) =
          detail::floating_base_project(data.oMi[i].rotation, data.f[i]);
    else
      data.tau[iv] = detail::one_dof_project(model.joint_types[i], model.joint_axes[i], data.f[i]);
    const int p = model.parents[i];
    if (p > 0) data.f[p] += data.liMi[i].act(data.f[i]);
  }
}

namespace detail {

/// Inverse dynamics once the kinematics are in data (propagate_kinematics at (q, v), and
/// set_contact_wrenches when there are contacts): the acceleration and force sweeps.
template <typename S>
void inverse_dynamics_after_kinematics(const Model<S>& model, Data<S>& data,
                                       const ConstVectorRef<S>& a, bool with_contacts) {
  const Motion<S> world_acceleration = -model.gravity;
  for (int i = 1; i < model.num_bodies(); ++i) {
    const int p = model.parents[i];
    const int iv = model.idx_v[i];
    Motion<S> joint_acceleration;
    if (model.joint_types[i] == JointType::FloatingBaseMRP)
      joint_acceleration =
          detail::floating_base_twist(data.oMi[i].rotation, a.template segment<6>(iv));
    else
      joint_acceleration =
          one_dof_motion_subspace(model.joint_types[i], model.joint_axes[i]) * a[iv];
    const Motion<S>& parent_acceleration = p > 0 ? data.a[p] : world_acceleration;
    data.a[i] = data.liMi[i].act_inverse(parent_acceleration) + joint_acceleration + data.c[i];
    const Inertia<S>& I = model.inertias[i];
    data.f[i] = I * data.a[i] + data.v[i].cross(I * data.v[i]);
    if (with_contacts) data.f[i] -= data.f_ext[i];
  }
  accumulate_joint_forces(model, data);
}

}  // namespace detail

/// Generalized forces (nv) that produce acceleration a at (q, v) under the contact forces
/// lambda (stacked as `contacts` orders them). Result in data.tau.
template <typename S>
const VectorX<S>& inverse_dynamics(const Model<S>& model, Data<S>& data, const ConstVectorRef<S>& q,
                                   const ConstVectorRef<S>& v, const ConstVectorRef<S>& a,
                                   ContactList contacts, const ConstVectorRef<S>& lambda) {
  check_size(a.size(), model.nv, "a");
  detail::propagate_kinematics(model, data, q, v);
  if (!contacts.empty()) set_contact_wrenches(model, data, contacts, lambda);
  detail::inverse_dynamics_after_kinematics(model, data, a, !contacts.empty());
  return data.tau;
}

/// Inverse dynamics without contact forces.
template <typename S>
const VectorX<S>& inverse_dynamics(const Model<S>& model, Data<S>& data, const ConstVectorRef<S>& q,
                                   const ConstVectorRef<S>& v, const ConstVectorRef<S>& a) {
  return inverse_dynamics(model, data, q, v, a, ContactList{}, VectorX<S>());
}

/// h(q, v) = C(q, v) v + g(q), the generalized forces at zero acceleration. Result in
/// data.nonlinear_effects.
template <typename S>
const VectorX<S>& nonlinear_effects(const Model<S>& model, Data<S>& data,
                                    const ConstVectorRef<S>& q, const ConstVectorRef<S>& v) {
  data.nonlinear_effects = inverse_dynamics(model, data, q, v, data.zeros);
  return data.nonlinear_effects;
}

/// g(q), the generalized gravity forces. Result in data.gravity_torque.
template <typename S>
const VectorX<S>& gravity_terms(const Model<S>& model, Data<S>& data, const ConstVectorRef<S>& q) {
  data.gravity_torque = inverse_dynamics(model, data, q, data.zeros, data.zeros);
  return data.gravity_torque;
}

extern template const VectorX<double>& inverse_dynamics<double>(const Model<double>&, Data<double>&,
                                                                const ConstVectorRef<double>&,
                                                                const ConstVectorRef<double>&,
                                                                const ConstVectorRef<double>&,
                                                                ContactList,
                                                                const ConstVectorRef<double>&);
extern template const VectorX<double>& inverse_dynamics<double>(const Model<double>&, Data<double>&,
                                                                const ConstVectorRef<double>&,
                                                                const ConstVectorRef<double>&,
                                                                const ConstVectorRef<double>&);
extern template const VectorX<double>& nonlinear_effects<double>(const Model<double>&,
                                                                 Data<double>&,
                                                                 const ConstVectorRef<double>&,
                                                                 const ConstVectorRef<double>&);
extern template const VectorX<double>& gravity_terms<double>(const Model<double>&, Data<double>&,
                                                             const ConstVectorRef<double>&);

}  // namespace torq
