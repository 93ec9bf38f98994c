#pragma once
// Exact first derivatives of forward dynamics, ddq = FD(q, v, tau, lambda). Differentiating
// ID(q, v, FD(q, v, tau, lambda), lambda) = tau gives
//   dFD/dq = -M^-1 dID/dq,  dFD/dv = -M^-1 dID/dv,  dFD/dtau = M^-1,  dFD/dlambda = M^-1 J^T,
// with dID evaluated at a = FD (Carpentier and Mansard, RSS 2018, sec. IV). One tree-sparse
// factorization of M serves FD itself and every column.
#include "torq/algorithms/forward_dynamics.hpp"
#include "torq/algorithms/inverse_dynamics_derivatives.hpp"
#include "torq/algorithms/mass_matrix.hpp"
#include "torq/algorithms/mass_matrix_factorization.hpp"

namespace torq {

/// Computes ddq = FD(q, v, tau, lambda) (data.ddq) and its derivatives data.ddq_dq (w.r.t.
/// q, MRP for a floating base), data.ddq_dv and data.ddq_dtau = M^-1 (tau: generalized
/// forces, nv). Leaves the factor of M in data.mass_matrix_ltl, for
/// forward_dynamics_contact_derivative, and M's upper triangle in data.mass_matrix (its
/// strict lower triangle is not written); data.dtau_dq and data.dtau_dv are not written.
template <typename S>
void forward_dynamics_derivatives(const Model<S>& model, Data<S>& data, const ConstVectorRef<S>& q,
                                  const ConstVectorRef<S>& v, const ConstVectorRef<S>& tau,
                                  ContactList contacts, const ConstVectorRef<S>& lambda) {
  check_size(tau.size(), model.nv, "tau (generalized forces)");
  detail::propagate_kinematics(model, data, q, v);
  if (!contacts.empty()) set_contact_wrenches(model, data, contacts, lambda);
  // ddq = M^-1 (tau - b), b = ID(q, v, 0, lambda) the bias forces, instead of a separate
  // articulated-body pass: the derivatives need M's factor anyway, so it is computed once
  // and serves ddq too.
  detail::inverse_dynamics_after_kinematics(model, data, data.zeros, !contacts.empty());
  mass_matrix_from_kinematics(model, data, MassMatrixTriangles::Upper);
  factorize_mass_matrix(model, data);
  data.ddq = tau - data.tau;
  solve_with_mass_matrix(model, data, data.ddq);
  // Inverse dynamics at a = FD reuses the kinematics, contact wrenches and M from above, and
  // leaves -dID/dq^T and -dID/dv^T in ddq_dq and ddq_dv.
  detail::inverse_dynamics_derivatives(model, data, q, v, data.ddq, contacts, lambda,
                                       detail::DerivativeInputs::KinematicsAndMassMatrix);
  // Solved transposed, dFD/dq^T = -dID/dq^T M^-1 (M is symmetric, and nq = nv), which
  // works on whole columns (solve_transposed_with_mass_matrix); M^-1 is its own transpose.
  data.ddq_dtau.setIdentity();
  solve_transposed_with_mass_matrix(
      model, data,
      {RightHandSides::WithinSubtree, RightHandSides::WithinSubtree, RightHandSides::Identity},
      data.ddq_dq, data.ddq_dv, data.ddq_dtau);
  data.ddq_dq.transposeInPlace();
  data.ddq_dv.transposeInPlace();
}

/// dFD/dlambda = M^-1 J_c^T (nv x dim lambda), after forward_dynamics_derivatives.
template <typename S, typename Derived>
void forward_dynamics_contact_derivative(const Model<S>& model, Data<S>& data, ContactList contacts,
                                         const Eigen::MatrixBase<Derived>& out) {
  auto& result = const_cast<Eigen::MatrixBase<Derived>&>(out);
  contact_jacobian_transpose(model, data, contacts, result);
  solve_with_mass_matrix(model, data, result);
}

extern template void forward_dynamics_derivatives<double>(const Model<double>&, Data<double>&,
                                                          const ConstVectorRef<double>&,
                                                          const ConstVectorRef<double>&,
                                                          const ConstVectorRef<double>&,
                                                          ContactList,
                                                          const ConstVectorRef<double>&);

}  // namespace torq
